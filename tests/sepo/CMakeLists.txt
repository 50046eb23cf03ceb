pointing_add_test(sepo_test SOURCES selection_test.cpp object_tracker_test.cpp interface_test.cpp
  LIBS pointing::sepo pointing::direction pointing::dataset ${OpenCV_LIBS})
# End to end on the rendered moved-object take (about 150 stereo frames rendered and matched).
pointing_add_test(sepo_e2e_test SOURCES moved_object_test.cpp
  LIBS pointing::sepo pointing::sim pointing::direction pointing::dataset ${OpenCV_LIBS}
  LABELS slow TIMEOUT 600)
# SEPO's accuracy study (training/eval/sepo.h) on simulated takes with an oracle ray.
pointing_add_test(sepo_eval_test SOURCES sepo_eval_test.cpp
  LIBS pointing::eval pointing::sim pointing::sepo pointing::dataset)
# The same take through the onboard chain (tracker, cascade with the shipped models/, interface),
# as pointing-robot --confirm raise-other-hand runs it. Does not pass yet (docs/sepo.md): pending.
pointing_add_test(sepo_chain_test SOURCES moved_object_chain_test.cpp
  LIBS pointing::sepo pointing::pipeline pointing::track pointing::detect pointing::hmm
  pointing::sim pointing::direction pointing::dataset ${OpenCV_LIBS}
  LABELS pending TIMEOUT 900)
