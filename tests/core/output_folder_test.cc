// Output folders (output_folder.h): what a run may replace, that nothing it
// did not write is deleted, and that a run killed at any step of the replace
// leaves a state the next run repairs.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/file_io.h"
#include "obslam/core/output_folder.h"

namespace obslam {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

// The names in a directory, sorted, hidden ones included.
std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A run's output: a.txt holding `text`, and sub/b.txt.
std::function<Status(const std::string&)> Output(const std::string& text) {
  return [text](const std::string& staging) {
    Status s = WriteFileAtomically(staging + "/a.txt", text);
    if (s.ok()) s = EnsureDirectory(staging + "/sub");
    if (s.ok()) s = WriteFileAtomically(staging + "/sub/b.txt", "b");
    return s;
  };
}

struct Notices {
  std::vector<std::string> lines;
  OutputFolderOptions Options(const std::string& command = "refine", bool overwrite = false) {
    OutputFolderOptions o;
    o.command = command;
    o.overwrite = overwrite;
    o.notice = [this](const std::string& line) { lines.push_back(line); };
    return o;
  }
  std::string All() const {
    std::string all;
    for (const std::string& l : lines) all += l + "\n";
    return all;
  }
};

TEST(OutputFolder, WritesTheMarkerListingEveryEntry) {
  ScratchDir dir;
  Notices n;
  ASSERT_TRUE(WriteOutputFolder(dir.File("out"), n.Options(), Output("1")).ok());
  EXPECT_EQ(Listing(dir.File("out")), (std::vector<std::string>{"a.txt", kOutputMarkerFile, "sub"}));
  const std::string marker = ReadText(dir.File("out/") + kOutputMarkerFile);
  EXPECT_NE(marker.find("\ncommand refine\n"), std::string::npos) << marker;
  EXPECT_NE(marker.find("\ndir sub/\n"), std::string::npos) << marker;
  EXPECT_NE(marker.find(" sub/b.txt\n"), std::string::npos) << marker;
  EXPECT_EQ(marker.find(".obslam-staging"), std::string::npos) << marker;
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"out"});  // no lock or temporary left
  EXPECT_TRUE(n.lines.empty()) << n.All();
}

TEST(OutputFolder, ReplacesItsOwnOutputAndRefusesForeignEntries) {
  ScratchDir dir;
  const std::string out = dir.File("out");
  Notices n;
  ASSERT_TRUE(WriteOutputFolder(out, n.Options(), Output("1")).ok());
  ASSERT_TRUE(WriteOutputFolder(out, n.Options(), Output("2")).ok());
  EXPECT_EQ(ReadText(out + "/a.txt"), "2");

  // A user's file next to the outputs: refused, named, untouched.
  WriteText(out + "/sub/notes.txt", "mine");
  Status s = WriteOutputFolder(out, n.Options(), Output("3"));
  EXPECT_EQ(s.message(), out + ": not replacing it: it holds entries `obslam refine` did not write (or that "
                               "changed since): sub/notes.txt; move them away, or give --overwrite to keep them "
                               "in the new folder");
  EXPECT_EQ(ReadText(out + "/a.txt"), "2");
  // --overwrite keeps it in the new folder.
  ASSERT_TRUE(WriteOutputFolder(out, n.Options("refine", true), Output("3")).ok());
  EXPECT_EQ(ReadText(out + "/a.txt"), "3");
  EXPECT_EQ(ReadText(out + "/sub/notes.txt"), "mine");
  EXPECT_NE(n.All().find("kept in " + out + " what obslam did not write: sub/notes.txt"), std::string::npos);
  // ... and the new marker does not claim it: still refused without --overwrite.
  EXPECT_FALSE(WriteOutputFolder(out, n.Options(), Output("4")).ok());
  fs::remove(out + "/sub/notes.txt");

  // A file obslam wrote but someone changed since is no longer obslam's.
  WriteText(out + "/a.txt", "edited by hand, longer");
  s = WriteOutputFolder(out, n.Options(), Output("5"));
  EXPECT_NE(s.message().find("a.txt"), std::string::npos) << s.message();
  // With --overwrite it would have to be overwritten: refused.
  s = WriteOutputFolder(out, n.Options("refine", true), Output("5"));
  EXPECT_EQ(s.message(), out + ": not writing it: a.txt in it was not written by `obslam refine` and would be "
                               "overwritten; choose another --out");
  EXPECT_EQ(ReadText(out + "/a.txt"), "edited by hand, longer");
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"out"});
}

TEST(OutputFolder, NeverReplacesWhatIsNotItsOwn) {
  ScratchDir dir;
  Notices n;
  // Another command's output.
  ASSERT_TRUE(WriteOutputFolder(dir.File("ekf"), n.Options("ekf"), Output("e")).ok());
  EXPECT_EQ(WriteOutputFolder(dir.File("ekf"), n.Options("refine"), Output("r")).message(),
            dir.File("ekf") + ": holds the output of `obslam ekf`, not of `obslam refine` (obslam-output.txt); "
                              "not replacing it: choose another --out");
  EXPECT_EQ(ReadText(dir.File("ekf/a.txt")), "e");
  // A user's folder, even one that looks like an output (summary.json).
  fs::create_directories(dir.File("logs"));
  WriteText(dir.File("logs/summary.json"), "{}");
  WriteText(dir.File("logs/imu.csv"), "real data");
  Status s = WriteOutputFolder(dir.File("logs"), n.Options(), Output("x"));
  EXPECT_NE(s.message().find("logs: not replacing it: it is not an output folder of `obslam refine` (no "
                             "obslam-output.txt) and holds imu.csv, summary.json;"),
            std::string::npos)
      << s.message();
  // With --overwrite the run writes into it and keeps every file.
  ASSERT_TRUE(WriteOutputFolder(dir.File("logs"), n.Options("refine", true), Output("x")).ok());
  EXPECT_EQ(ReadText(dir.File("logs/imu.csv")), "real data");
  EXPECT_EQ(ReadText(dir.File("logs/summary.json")), "{}");
  EXPECT_EQ(ReadText(dir.File("logs/a.txt")), "x");
  // A garbled marker makes the folder foreign.
  fs::create_directories(dir.File("garbled"));
  WriteText(dir.File("garbled/") + kOutputMarkerFile, "command refine\nrun xyz\n");
  s = WriteOutputFolder(dir.File("garbled"), n.Options(), Output("x"));
  EXPECT_NE(s.message().find("garbled/obslam-output.txt:2: not a line of an obslam output marker"),
            std::string::npos)
      << s.message();
  // A file, a symbolic link, an unusable path.
  WriteText(dir.File("file"), "x");
  EXPECT_EQ(WriteOutputFolder(dir.File("file"), n.Options(), Output("x")).message(),
            dir.File("file") + ": exists and is not a directory");
  fs::create_directory_symlink(dir.File("ekf"), dir.File("link"));
  EXPECT_EQ(WriteOutputFolder(dir.File("link"), n.Options("ekf"), Output("x")).message(),
            dir.File("link") + ": is a symbolic link; give the folder it points to as --out");
  EXPECT_EQ(ReadText(dir.File("ekf/a.txt")), "e");
  EXPECT_FALSE(WriteOutputFolder(dir.File("file/x"), n.Options(), Output("x")).ok());
  EXPECT_FALSE(WriteOutputFolder("", n.Options(), Output("x")).ok());
  const Status too_long = WriteOutputFolder(dir.File(std::string(250, 'n')), n.Options(), Output("x"));
  EXPECT_NE(too_long.message().find("File name too long"), std::string::npos) << too_long.message();
  EXPECT_EQ(Listing(dir.path()), (std::vector<std::string>{"ekf", "file", "garbled", "link", "logs"}));
}

TEST(OutputFolder, NeverHoldsItsInput) {
  ScratchDir dir;
  Notices n;
  ASSERT_TRUE(WriteOutputFolder(dir.File("d"), n.Options(), Output("1")).ok());
  ASSERT_TRUE(WriteOutputFolder(dir.File("d/data"), n.Options("simulate"), Output("data")).ok());
  // The input inside the output folder, the input itself, through a link.
  OutputFolderOptions o = n.Options();
  o.inputs = {dir.File("d/data")};
  EXPECT_EQ(WriteOutputFolder(dir.File("d"), o, Output("2")).message(),
            dir.File("d") + ": holds the input " + dir.File("d/data") +
                "; the output must go to another folder (it would replace the input)");
  o.command = "simulate";
  EXPECT_FALSE(WriteOutputFolder(dir.File("d/data"), o, Output("2")).ok());
  fs::create_directory_symlink(dir.File("d/data"), dir.File("alias"));
  o.inputs = {dir.File("alias") + "/a.txt"};
  EXPECT_FALSE(WriteOutputFolder(dir.File("d/data/"), o, Output("2")).ok());
  o.overwrite = true;  // --overwrite does not change that
  EXPECT_FALSE(WriteOutputFolder(dir.File("d/data"), o, Output("2")).ok());
  EXPECT_EQ(ReadText(dir.File("d/data/a.txt")), "data");
  // An input elsewhere, or a name that is no file (a built-in scenario), is fine.
  o.inputs = {dir.File("alias"), "paper-case-2"};
  EXPECT_TRUE(WriteOutputFolder(dir.File("e"), o, Output("3")).ok());
}

// Runs WriteOutputFolder(out, ...) in a child process that SIGKILLs itself
// after `step`; returns whether it died of SIGKILL.
bool KilledAt(const std::string& out, OutputFolderOptions options, ReplaceStep step, const std::string& text) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    options.after_step = [step](ReplaceStep s) {
      if (s == step) ::raise(SIGKILL);
    };
    options.notice = nullptr;
    const Status s = WriteOutputFolder(out, options, Output(text));
    ::_exit(s.ok() ? 0 : 3);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

TEST(OutputFolder, RecoversFromARunKilledAtAnyStep) {
  for (const bool overwrite : {false, true}) {
    for (const ReplaceStep step : {ReplaceStep::kStagingWritten, ReplaceStep::kMovedAside, ReplaceStep::kInPlace}) {
      SCOPED_TRACE(::testing::Message() << "overwrite " << overwrite << ", step " << static_cast<int>(step));
      ScratchDir dir;
      const std::string out = dir.File("out");
      Notices n;
      ASSERT_TRUE(WriteOutputFolder(out, n.Options(), Output("old")).ok());
      if (overwrite) WriteText(out + "/notes.txt", "mine");
      ASSERT_TRUE(KilledAt(out, n.Options("refine", overwrite), step, "new"));
      EXPECT_GT(Listing(dir.path()).size(), 1u);  // the kill left a sibling
      EXPECT_EQ(fs::exists(out), step != ReplaceStep::kMovedAside);

      // The next run (here a Prepare, as every command does first) repairs it.
      ASSERT_TRUE(OutputFolder::Prepare(out, n.Options("refine", overwrite)).ok());
      EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"out"}) << n.All();
      const std::string expected = step == ReplaceStep::kInPlace ? "new" : "old";
      EXPECT_EQ(ReadText(out + "/a.txt"), expected);
      if (overwrite) {
        EXPECT_EQ(ReadText(out + "/notes.txt"), "mine");
      }
      // kStagingWritten: the temporary folder removed; kMovedAside: DIR
      // restored, then the temporary removed; kInPlace: the old folder
      // disposed of (and the user's file kept).
      const std::size_t notices = step == ReplaceStep::kStagingWritten ? 1u
                                  : step == ReplaceStep::kMovedAside   ? 2u
                                                                       : (overwrite ? 2u : 1u);
      ASSERT_EQ(n.lines.size(), notices) << n.All();
      if (step == ReplaceStep::kMovedAside) {
        EXPECT_EQ(n.lines[0].rfind("restored " + out + " from " + dir.File(".out.old-"), 0), 0u) << n.All();
      } else if (step == ReplaceStep::kInPlace) {
        EXPECT_EQ(n.lines[0].rfind("finished replacing " + out + " for a run that was killed", 0), 0u) << n.All();
      }
      EXPECT_EQ(n.lines.back().rfind("removed " + dir.File(".out.tmp-"), 0) == 0,
                step != ReplaceStep::kInPlace)
          << n.All();
    }
  }
}

TEST(OutputFolder, LeavesTheStagingOfALiveRunAlone) {
  ScratchDir dir;
  const std::string out = dir.File("out");
  Notices n;
  StatusOr<OutputFolder> a = OutputFolder::Prepare(out, n.Options());
  ASSERT_TRUE(a.ok());
  const Status written = a.value().Commit([&](const std::string& staging) {
    // While this run writes, another prepares the same folder: it must not
    // take this run's staging folder for a killed run's.
    EXPECT_TRUE(OutputFolder::Prepare(out, n.Options()).ok());
    EXPECT_TRUE(fs::exists(staging));
    return Output("a")(staging);
  });
  ASSERT_TRUE(written.ok()) << written.message();
  EXPECT_TRUE(n.lines.empty()) << n.All();
  EXPECT_EQ(ReadText(out + "/a.txt"), "a");
}

TEST(OutputFolder, TheLoserOfConcurrentWritersIsToldAndTheWinnerKept) {
  ScratchDir dir;
  const std::string out = dir.File("out");
  Notices n;
  for (const bool existed : {false, true}) {
    StatusOr<OutputFolder> slow = OutputFolder::Prepare(out, n.Options());
    ASSERT_TRUE(slow.ok());
    const Status lost = slow.value().Commit([&](const std::string& staging) {
      // Another run replaces the folder while this one writes.
      EXPECT_TRUE(WriteOutputFolder(out, n.Options(), Output("fast")).ok());
      return Output("slow")(staging);
    });
    EXPECT_EQ(lost.message().rfind(out + ": another obslam process (`obslam refine`, pid " +
                                       std::to_string(::getpid()) + ") replaced this folder while this run was writing;",
                                   0),
              0u)
        << existed << ": " << lost.message();
    EXPECT_EQ(ReadText(out + "/a.txt"), "fast");
    EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"out"});
  }
}

TEST(OutputFolder, AFailedWriteLeavesNothing) {
  ScratchDir dir;
  Notices n;
  ASSERT_TRUE(WriteOutputFolder(dir.File("out"), n.Options(), Output("1")).ok());
  const Status failed = WriteOutputFolder(dir.File("out"), n.Options(), [](const std::string& staging) {
    WriteText(staging + "/partial.txt", "half");
    return Status::Error("disk on fire");
  });
  EXPECT_EQ(failed.message(), dir.File("out") + ": not written: disk on fire");
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"out"});
  EXPECT_EQ(ReadText(dir.File("out/a.txt")), "1");
  EXPECT_FALSE(fs::exists(dir.File("out/partial.txt")));
}

}  // namespace
}  // namespace obslam
