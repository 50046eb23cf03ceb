#include "common/cli.h"

#include <gtest/gtest.h>

#include <boost/program_options/errors.hpp>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace pointing {
namespace {

char kTool[] = "tool";
char* kArgv[] = {kTool, nullptr};

TEST(RunCli, ReturnsTheToolsExitCodeAndPassesItsArguments) {
  testing::internal::CaptureStderr();
  const int code = RunCli("tool", 1, kArgv, [](int argc, char** argv) {
    return argc == 1 && std::string(argv[0]) == "tool" ? 7 : 0;
  });
  EXPECT_EQ(code, 7);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(RunCli, AnExceptionIsOneLineAndExitCodeTwo) {
  testing::internal::CaptureStderr();
  const int code = RunCli("pointing-x", 1, kArgv, [](int, char**) -> int {
    throw FileError("a.yml", "key", "expected a number");
  });
  EXPECT_EQ(code, 2);
  const std::string text = testing::internal::GetCapturedStderr();
  EXPECT_EQ(text, "pointing-x: " +
                      std::string(FileError("a.yml", "key", "expected a number").what()) + "\n");
}

TEST(RunCli, AUsageErrorPointsToHelp) {
  testing::internal::CaptureStderr();
  const int code = RunCli("pointing-x", 1, kArgv, [](int, char**) -> int {
    throw boost::program_options::error("unrecognised option '--bogus'");
  });
  EXPECT_EQ(code, 2);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "pointing-x: unrecognised option '--bogus' (see --help)\n");
}

TEST(RunCli, AContractErrorIsOneLine) {
  testing::internal::CaptureStderr();
  const int code = RunCli("pointing-x", 1, kArgv,
                          [](int, char**) -> int { throw std::invalid_argument("bad"); });
  EXPECT_EQ(code, 2);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "pointing-x: bad\n");
}

}  // namespace
}  // namespace pointing
