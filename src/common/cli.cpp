#include "common/cli.h"

#include <boost/program_options/errors.hpp>
#include <exception>
#include <iostream>

namespace pointing {

int RunCli(std::string_view tool, int argc, char** argv,
           const std::function<int(int, char**)>& run) {
  try {
    return run(argc, argv);
  } catch (const boost::program_options::error& e) {
    std::cerr << tool << ": " << e.what() << " (see --help)\n";
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
  }
  return 2;
}

}  // namespace pointing
