#include "common/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "common/check.h"
#include "support/scratch_dir.h"

namespace fs = std::filesystem;

namespace pointing {
namespace {

TEST(CheckWritable, FailsForAMissingFolderOrAFolderAndLeavesNothingBehind) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  EXPECT_NO_THROW(CheckWritable(d / "out.csv"));
  EXPECT_TRUE(fs::is_empty(d));  // neither the file nor its temporary
  EXPECT_THROW(CheckWritable(d / "missing" / "out.csv"), FileError);
  EXPECT_THROW(CheckWritable(d), FileError);
  WriteFileAtomically(d / "old.csv", std::string("kept"));
  EXPECT_NO_THROW(CheckWritable(d / "old.csv"));
  EXPECT_EQ(ReadTextFile(d / "old.csv"), "kept");  // an existing file is not touched
}

TEST(WriteFileAtomically, WritesAndReadsBack) {
  const testing::ScratchDir scratch;
  const fs::path f = scratch / "a.txt";
  WriteFileAtomically(f, std::string("hello\n"));
  EXPECT_EQ(ReadTextFile(f), "hello\n");
}

TEST(WriteFileAtomically, FailedWriteLeavesOldFileAndNoTemporary) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  const fs::path f = d / "a.txt";
  WriteFileAtomically(f, std::string("old"));
  EXPECT_THROW(WriteFileAtomically(f,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("boom");
                                   }),
               std::runtime_error);
  EXPECT_EQ(ReadTextFile(f), "old");
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(WriteFileAtomically, UnwritableFolderThrowsFileError) {
  EXPECT_THROW(WriteFileAtomically("/nonexistent_dir_xyz/a.txt", std::string("x")), FileError);
}

TEST(Check, ThrowsInvalidArgumentNamingCondition) {
  try {
    POINTING_CHECK(1 + 1 == 3, "arithmetic");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1 + 1 == 3"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("arithmetic"), std::string::npos);
  }
}

}  // namespace
}  // namespace pointing
