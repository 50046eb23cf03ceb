// Issue 8: no heap allocation per frame in the steady state by the project's own code, shown by a
// counting global operator new and, outside the sanitizer build, counting malloc, calloc,
// realloc, posix_memalign and aligned_alloc (Eigen's dynamic matrices allocate there). This test
// is its own executable because of that.
//
// The onboard chain of pointing-robot / pointing-bench runs on a rendered take (subject 1 of
// seed 1 at 30 frames/s, 320x240); after a warm-up every allocation during each stage is
// counted and its call site recorded. OpenCV's internal buffers (cv::Mat data goes through
// cv::fastMalloc) are out of scope: a site whose allocating caller is in an OpenCV library is
// listed as OpenCV-internal. The stages owned by src/direction and
// src/pipeline must not allocate at all (pipeline_allocation_test); the other stages' allocations
// are printed with their call sites, and pipeline_allocation_chain_test asserts none by the
// project's code in any stage.
#include <cxxabi.h>
#include <execinfo.h>
#include <gtest/gtest.h>
#include <cerrno>
#include <cstdlib>

#include <cstdlib>
#include <iostream>
#include <map>
#include <new>
#include <opencv2/core/utility.hpp>
#include <string>

#include "capture/calibration.h"
#include "pipeline/cascade_provider.h"
#include "pipeline/recognizer.h"
#include "pipeline/tools/camera_of.h"
#include "sim/renderer.h"
#include "sim/simulator.h"
#include "track/body_tracker.h"

namespace {

// The counter: only while `counting`, and not for allocations made while recording one.
constexpr int kMaxSites = 512, kDepth = 16;
bool counting = false;
bool recording = false;
long allocations = 0;
int sites = 0;
void* site_frames[kMaxSites][kDepth];
int site_depth[kMaxSites];

void Record() {
  if (counting && !recording) {
    recording = true;
    ++allocations;
    if (sites < kMaxSites) site_depth[sites] = backtrace(site_frames[sites], kDepth), ++sites;
    recording = false;
  }
}

}  // namespace

// malloc and its relatives are counted too (Eigen's dynamic matrices and C code allocate there),
// by interposing glibc's; not under AddressSanitizer, whose allocator replaces them.
#if defined(__SANITIZE_ADDRESS__)
#define POINTING_COUNT_MALLOC 0
namespace {
void* RawMalloc(std::size_t n) { return std::malloc(n); }
}  // namespace
#else
#define POINTING_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t count, std::size_t n);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t alignment, std::size_t n);
void* malloc(std::size_t n) {
  Record();
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) {
  Record();
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) {
  Record();
  return __libc_realloc(p, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  Record();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : ENOMEM;
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  Record();
  return __libc_memalign(alignment, n);
}
}
namespace {
void* RawMalloc(std::size_t n) { return __libc_malloc(n); }
}  // namespace
#endif

namespace {
void* Allocate(std::size_t n) {
  Record();
  void* p = RawMalloc(n ? n : 1);  // counted once, here
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return Allocate(n); }
void* operator new[](std::size_t n) { return Allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace pointing {
namespace {

std::string Demangle(const char* symbol) {
  // "binary(mangled+0x12) [0x...]" -> the demangled function name
  std::string s(symbol);
  const auto open = s.find('('), plus = s.find('+', open);
  if (open == std::string::npos || plus == std::string::npos || plus == open + 1) return s;
  const std::string mangled = s.substr(open + 1, plus - open - 1);
  int status = 0;
  char* name = abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status);
  std::string out = status == 0 && name ? name : mangled;
  std::free(name);
  return out;
}

// The first frame of each recorded site that belongs to the project (namespace pointing::),
// with its count, most frequent first. A site whose allocating caller (the first frame above
// operator new that is not the C++ runtime) lies in an OpenCV library is OpenCV's own buffer
// and is listed as "OpenCV-internal, called from ...".
std::multimap<long, std::string, std::greater<>> CallSites() {
  std::map<std::string, long> by_site;
  const bool was = counting;
  counting = false;
  for (int i = 0; i < sites; ++i) {
    char** symbols = backtrace_symbols(site_frames[i], site_depth[i]);
    std::string site = "(no pointing:: frame)";
    bool opencv = false;
    for (int k = 1; k < site_depth[i] && symbols; ++k) {
      const std::string raw = symbols[k];
      // The C++ runtime, including standard-library templates instantiated in this executable:
      // -rdynamic exports them and OpenCV's own calls bind to them (e.g. its std::vector growth).
      const std::string name = Demangle(symbols[k]);
      if (raw.find("libstdc++") != std::string::npos || raw.find("Allocate") != std::string::npos ||
          raw.find("libc.so") != std::string::npos || raw.find("Record") != std::string::npos ||
          name == "malloc" || name == "calloc" || name == "realloc" || name == "posix_memalign" ||
          name == "aligned_alloc" || raw.find("_Znwm") != std::string::npos ||
          raw.find("_Znam") != std::string::npos || name.rfind("std::", 0) == 0 ||
          name.rfind("__gnu_cxx::", 0) == 0)
        continue;
      opencv = raw.find("libopencv") != std::string::npos;
      break;
    }
    for (int k = 1; k < site_depth[i] && symbols; ++k) {
      const std::string name = Demangle(symbols[k]);
      if (name.find("pointing::") != std::string::npos &&
          name.find("Allocate") == std::string::npos && name.find("Record") == std::string::npos) {
        site = name.substr(0, 160);
        break;
      }
    }
    std::free(symbols);
    ++by_site[opencv ? "OpenCV-internal, called from " + site : site];
  }
  counting = was;
  std::multimap<long, std::string, std::greater<>> out;
  for (const auto& [site, n] : by_site) out.emplace(n, site);
  return out;
}

struct StageCount {
  long allocations = 0;  ///< all operator new and (outside the sanitizers) malloc-family calls
  long own = 0;          ///< those not made inside OpenCV
  std::multimap<long, std::string, std::greater<>> sites;
};

template <typename F>
void Count(bool on, StageCount* stage, F&& f) {
  allocations = 0;
  sites = 0;
  counting = on;
  f();
  counting = false;
  if (!on) return;
  stage->allocations += allocations;
  for (const auto& site : CallSites()) {
    if (site.second.rfind("OpenCV-internal", 0) != 0) stage->own += site.first;
    stage->sites.insert(site);
  }
}

void Print(const char* name, const StageCount& s, int frames) {
  std::cout << name << ": " << s.allocations << " allocations in " << frames << " frames, " << s.own
            << " by the project's code\n";
  std::map<std::string, long> merged;
  for (const auto& [n, site] : s.sites) merged[site] += n;
  for (const auto& [site, n] : merged) std::cout << "  " << n << "  " << site << "\n";
}

#ifdef POINTING_ALLOCATION_WHOLE_CHAIN
#define POINTING_ALLOCATION_TEST_NAME NoHeapAllocationPerFrameInAnyStage
#else
#define POINTING_ALLOCATION_TEST_NAME NoHeapAllocationPerFrameByDirectionAndPipeline
#endif

TEST(SteadyState, POINTING_ALLOCATION_TEST_NAME) {
  cv::setNumThreads(1);
  sim::SimulatorOptions o;
  o.subjects = 1;
  o.markers = false;
  o.cascade_takes = 1;
  o.fps = 30.0;
  const sim::Simulator simulator(o);
  const sim::SimulatedTake take = simulator.Simulate(simulator.Scripts().front());
  sim::Renderer renderer(simulator.world(), simulator.camera(), sim::RenderOptions{}, 1);
  renderer.SetSubject(take.script.subject);
  capture::StereoCalibration calibration = simulator.camera().ToCalibration();
  calibration.rectified = false;  // real remap maps, as for a camera
  const capture::Rectification rectification = capture::ComputeRectification(calibration);
  const detect::StereoCamera camera = pipeline::CameraOf(calibration, rectification);
  const dataset::Scene& scene = simulator.world().scene;
  track::BodyTracker tracker(camera);
  pipeline::CascadePhaseProvider cascade(std::filesystem::path(POINTING_SOURCE_DIR) / "models",
                                         scene);
  pipeline::Recognizer recognizer(scene, nullptr);

  // Warm-up: the first gestures (every task once) fill every buffer to its steady size.
  const int warmup = 450, frames = std::min<int>(900, static_cast<int>(take.poses.size()));
  ASSERT_GT(frames, warmup + 100);
  StageCount rectify, track, cascade_count, recognize;
  sim::RenderedFrame rendered;
  cv::Mat left, right;
  track::FrameInput input;
  std::int64_t events = 0;
  for (int k = 0; k < frames; ++k) {
    renderer.Render(take.poses[k], &rendered);
    const bool on = k >= warmup;
    Count(on, &rectify,
          [&] { capture::Rectify(rectification, rendered.left, rendered.right, &left, &right); });
    dataset::TrackRow row;
    Count(on, &track, [&] {
      input.frame = k;
      input.time_s = take.take.tracks[k].time_s;
      input.left = left;
      input.right = right;
      row = track::ToTrackRow(tracker.Process(input));
    });
    pipeline::PhaseEstimate estimate;
    Count(on, &cascade_count, [&] { estimate = cascade.Step(row); });
    Count(on, &recognize, [&] { events += recognizer.Process(row, estimate).events.size(); });
  }
  const int counted = frames - warmup;
  Print("rectify (src/capture)", rectify, counted);
  Print("tracker (src/detect, src/track)", track, counted);
  Print("cascade (src/hmm via pipeline::CascadePhaseProvider)", cascade_count, counted);
  Print("recognizer (src/direction, src/pipeline)", recognize, counted);
  EXPECT_GT(events, 0) << "the take produced no event: the recognizer stage was not exercised";
  EXPECT_EQ(recognize.allocations, 0) << "src/direction, src/pipeline";
#ifdef POINTING_ALLOCATION_WHOLE_CHAIN
  // The acceptance of issue 8 for the whole chain.
  EXPECT_EQ(cascade_count.own, 0) << "src/hmm";
  EXPECT_EQ(track.own, 0) << "src/detect, src/track";
  EXPECT_EQ(rectify.own, 0) << "src/capture";
#endif
}

}  // namespace
}  // namespace pointing
