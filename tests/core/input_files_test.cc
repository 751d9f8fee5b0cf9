// What the readers open and how they read it: regular files only (a FIFO
// must not hang, a device must not pass for an empty file, a directory must
// not pass for a large one), files streamed rather than loaded (a huge sparse
// file fails at its first line), and nothing from a file echoed raw.

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/message_text.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/tum_io.h"

namespace obslam {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

using testing::kImuHeader;

// Every reader on one path: (name, its message).
std::vector<std::pair<std::string, std::string>> ReadWithEveryReader(const std::string& path) {
  return {{"imu", ReadImuCsv(path).status().message()},
          {"tum", ReadTum(path).status().message()},
          {"dataset.yaml", ReadDatasetConfig(path).status().message()},
          {"scenario", LoadScenario(path).status().message()}};
}

TEST(InputFiles, OnlyRegularFilesAreRead) {
  ScratchDir dir;
  const std::string fifo = dir.File("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ::alarm(60);  // a reader that blocks on the FIFO fails here instead of hanging
  for (const auto& [reader, message] : ReadWithEveryReader(fifo)) {
    EXPECT_EQ(message, fifo + ": is a FIFO (named pipe), not a regular file; obslam reads regular files only")
        << reader;
  }
  ::alarm(0);
  fs::create_symlink("/dev/zero", dir.File("zero"));
  for (const auto& [reader, message] : ReadWithEveryReader(dir.File("zero"))) {
    EXPECT_EQ(message, dir.File("zero") + ": is a character device, not a regular file; obslam reads regular files only")
        << reader;
  }
  fs::create_directory(dir.File("folder"));
  for (const auto& [reader, message] : ReadWithEveryReader(dir.File("folder"))) {
    EXPECT_EQ(message, dir.File("folder") + ": is a directory, not a file") << reader;
  }
  for (const auto& [reader, message] : ReadWithEveryReader(dir.File("missing"))) {
    if (reader == "scenario") continue;  // a missing file may be a built-in name
    EXPECT_EQ(message, dir.File("missing") + ": cannot open: No such file or directory") << reader;
  }
}

TEST(InputFiles, HugeAndBinaryFilesFailFastNamingTheLine) {
  ScratchDir dir;
  // A sparse file of 1 GiB of NUL bytes: refused at line 1, after one chunk.
  const std::string sparse = dir.File("sparse.csv");
  WriteText(sparse, "");
  fs::resize_file(sparse, std::uintmax_t{1} << 30);
  EXPECT_EQ(ReadImuCsv(sparse).status().message(), sparse + ":1: holds a NUL byte: a binary file, not text");
  EXPECT_EQ(ReadTum(sparse).status().message(), sparse + ":1: holds a NUL byte: a binary file, not text");
  // Larger than the reader's limit: refused before reading.
  fs::resize_file(sparse, std::uintmax_t{3} << 30);
  EXPECT_EQ(ReadImuCsv(sparse).status().message(),
            sparse + ": 3 GiB, larger than the 2 GiB obslam reads in one file");
  const std::string yaml = dir.File("big.yaml");
  WriteText(yaml, "");
  fs::resize_file(yaml, std::uintmax_t{17} << 20);
  EXPECT_EQ(LoadScenarioFile(yaml).status().message(),
            yaml + ": 17 MiB, larger than the limit of 16 MiB for this kind of file");
  // A NUL after the header, and a line longer than 64 KiB.
  WriteText(dir.File("nul.csv"), std::string(kImuHeader) + "1000,0,0,0,0,0,0\n2000,0,0" + std::string(1, '\0') + "\n");
  EXPECT_EQ(ReadImuCsv(dir.File("nul.csv")).status().message(),
            dir.File("nul.csv") + ":3: holds a NUL byte: a binary file, not text");
  WriteText(dir.File("long.csv"), std::string(kImuHeader) + std::string(65537, '1') + "\n");
  EXPECT_EQ(ReadImuCsv(dir.File("long.csv")).status().message(),
            dir.File("long.csv") + ":2: longer than 64 KiB: not a line of a text file");
}

TEST(InputFiles, LinesAcrossChunkBoundariesReadExactly) {
  // 40,000 samples (~3.4 MB): lines cross the 1 MiB chunk boundaries.
  ScratchDir dir;
  std::mt19937 rng(3);
  std::vector<ImuSample> samples;
  const std::vector<TimeNs> times = testing::RandomTimes(&rng, 40000, 1403715523912140000);
  for (TimeNs t : times) samples.push_back({t, testing::RandomVector(&rng), testing::RandomVector(&rng)});
  ASSERT_TRUE(WriteImuCsv(dir.File("imu.csv"), samples).ok());
  ASSERT_GT(fs::file_size(dir.File("imu.csv")), 3u << 20);
  const StatusOr<std::vector<ImuSample>> read = ReadImuCsv(dir.File("imu.csv"));
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read.value().size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ASSERT_EQ(read.value()[k].t_ns, samples[k].t_ns) << k;
    ASSERT_EQ(read.value()[k].f_b, samples[k].f_b) << k;
  }
  // Without a final line ending, and with the error on the last line.
  std::string text = ReadText(dir.File("imu.csv"));
  text.pop_back();
  WriteText(dir.File("cut.csv"), text + "x");
  EXPECT_EQ(ReadImuCsv(dir.File("cut.csv")).status().message().rfind(dir.File("cut.csv") + ":40001: column 7", 0), 0u);
}

TEST(InputFiles, MessagesEscapeBinaryAndCutLongValues) {
  ScratchDir dir;
  WriteText(dir.File("imu.csv"), std::string(kImuHeader) + "1000,\x1b[31mred\xff,0,0,0,0,0\n");
  EXPECT_EQ(ReadImuCsv(dir.File("imu.csv")).status().message(),
            dir.File("imu.csv") + ":2: column 2 (w_RS_S_x [rad s^-1]): expected a number, got '\\x1b[31mred\\xff'");
  WriteText(dir.File("s.yaml"), "name: x\ngravity: \"\x07" + std::string(5000, 'g') + "\"\n");
  const std::string message = LoadScenarioFile(dir.File("s.yaml")).status().message();
  EXPECT_NE(message.find("gravity: expected a number, got '\\x07ggg"), std::string::npos) << message;
  EXPECT_LT(message.size(), 200u) << message;
  WriteText(dir.File("k.yaml"), "\"\x1b]0;title\x07\": 1\n");
  const std::string key = LoadScenarioFile(dir.File("k.yaml")).status().message();
  EXPECT_NE(key.find("\\x1b]0;title\\x07: unknown key"), std::string::npos) << key;
  EXPECT_EQ(EscapeForMessage(key), key);  // nothing left to escape
  // Valid UTF-8 is kept; escaping twice changes nothing; cuts keep characters whole.
  EXPECT_EQ(EscapeForMessage("Zürich \xe2\x82\xac \xc3"), "Zürich \xe2\x82\xac \\xc3");
  EXPECT_EQ(EscapeForMessage(EscapeForMessage("a\x01z")), "a\\x01z");
  EXPECT_EQ(QuoteForMessage("\xc3\xbc\xc3\xbc", 3), "'\xc3\xbc...'");
  EXPECT_EQ(EscapeForMessage("two\nlines", /*keep_newlines=*/true), "two\nlines");
  EXPECT_EQ(EscapeForMessage("two\nlines"), "two\\x0alines");
}

}  // namespace
}  // namespace obslam
