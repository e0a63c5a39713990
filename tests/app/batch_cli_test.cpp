// End-to-end tests of `stipple render` with several photos (a batch) through the real binary:
// the -o and --points patterns, a bad photo among good ones, the refused command lines, the
// bytes against single renders, and the progress bar on a terminal.

#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace stipple::test {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) {
  std::string quoted(1, '\'');
  quoted += p.string();
  quoted += '\'';
  return quoted;
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// Lines of `text` that contain `part`.
std::vector<std::string> lines_with(const std::string& text, const std::string& part) {
  std::vector<std::string> found;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string line = text.substr(begin, end - begin);
    if (line.find(part) != std::string::npos) found.push_back(line);
    begin = end + 1;
  }
  return found;
}

// Files below `folder`, as paths relative to it, sorted.
std::vector<std::string> files_in(const fs::path& folder) {
  std::vector<std::string> names;
  if (!fs::exists(folder)) return names;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) names.push_back(fs::relative(entry.path(), folder).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Few sampling cells: each photo renders in a fraction of a second.
const std::string fast = " --resolution 200 ";

class Batch : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(in / "sub");
    fs::create_directories(out);
    fs::copy_file(shared_image("horse.png"), in / "horse.png");
    fs::copy_file(shared_image("text.png"), in / "text.png");
    fs::copy_file(shared_image("rocket.jpg"), in / "sub" / "rocket.jpg");
  }
  std::string photos() const {
    return q(in / "horse.png") + " " + q(in / "text.png") + " " + q(in / "sub" / "rocket.jpg");
  }
  TempDir dir;
  fs::path in = dir / "in", out = dir / "out";
};

TEST_F(Batch, EveryPatternIsWrittenForEveryPhoto) {
  const auto r = run_stipple("render " + photos() + fast + "-o " + q(out / "{stem}.svg") + " -o " +
                             q(out / "{name}.png") + " -o '{dir}/{stem}-beside.pdf'" +
                             " --points " + q(out / "{stem}.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> expected{"horse.csv",  "horse.png.png",  "horse.svg",
                                          "rocket.csv", "rocket.jpg.png", "rocket.svg",
                                          "text.csv",   "text.png.png",   "text.svg"};
  EXPECT_EQ(files_in(out), expected);
  // {dir} is each photo's folder as given: the PDFs lie beside their photos.
  EXPECT_TRUE(fs::is_regular_file(in / "horse-beside.pdf"));
  EXPECT_TRUE(fs::is_regular_file(in / "text-beside.pdf"));
  EXPECT_TRUE(fs::is_regular_file(in / "sub" / "rocket-beside.pdf"));
  // A line per photo, named by its path, and the summary.
  for (const char* photo : {"horse.png", "text.png", "sub/rocket.jpg"}) {
    EXPECT_EQ(lines_with(r.output, (in / photo).string() + ": ").size(), 1u) << r.output;
  }
  EXPECT_EQ(count(r.output, " dots ("), 3u) << r.output;
  EXPECT_NE(r.output.find("rendered 3 of 3 photos, 0 failed, "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\033["), std::string::npos) << "a bar without a terminal";
}

TEST_F(Batch, OutputsAreTheBytesOfSingleRenders) {
  // Each photo alone, then all together: on two threads two photos at once, on one thread
  // one after another. A colour style too: its inks are sampled in parallel within a photo.
  for (const std::string style : {"", " --style cmyk"}) {
    const std::string options = fast + style + " -q";
    const std::vector<std::string> names{"horse.png", "text.png", "sub/rocket.jpg"};
    for (const std::string& name : names) {
      const fs::path stem = fs::path(name).stem();
      const fs::path single = out / "single";
      fs::create_directories(single);
      const auto r = run_stipple("render " + q(in / name) + options + " -o " +
                                 q(single / (stem.string() + ".png")) + " -o " +
                                 q(single / (stem.string() + ".svg")) + " -o " +
                                 q(single / (stem.string() + ".pdf")) + " --points " +
                                 q(single / (stem.string() + ".csv")));
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    for (const std::string threads : {"--threads 2", "--threads 1"}) {
      const fs::path batch = out / "batch";
      fs::remove_all(batch);
      fs::create_directories(batch);
      const auto r =
          run_stipple(threads + " render --jobs 2 " + photos() + options + " -o " +
                      q(batch / "{stem}.png") + " -o " + q(batch / "{stem}.svg") + " -o " +
                      q(batch / "{stem}.pdf") + " --points " + q(batch / "{stem}.csv"));
      ASSERT_EQ(r.exit_code, 0) << r.output;
      const auto files = files_in(out / "single");
      ASSERT_EQ(files.size(), 12u);
      EXPECT_EQ(files_in(batch), files);
      for (const std::string& file : files) {
        EXPECT_TRUE(read_file(out / "single" / file) == read_file(batch / file))
            << file << " differs with " << threads << style;
      }
    }
    fs::remove_all(out / "single");
  }
}

TEST_F(Batch, BadPhotosFailAloneAndLeaveNoFile) {
  const std::string bytes = read_file(in / "horse.png");
  write_file(in / "cut.png", bytes.substr(0, bytes.size() / 2));
  write_file(in / "notes.jpg", "not a photo\n");
  const auto r = run_stipple("render " + q(in / "horse.png") + " " + q(in / "cut.png") + " " +
                             q(in / "sub" / "rocket.jpg") + " " + q(in / "notes.jpg") + " " +
                             q(in / "missing.png") + " " + q(in / "text.png") + fast + "-o " +
                             q(out / "{stem}.png") + " -o " + q(out / "{stem}.svg") + " --points " +
                             q(out / "{stem}.csv"));
  EXPECT_EQ(r.exit_code, 5) << r.output;
  // One error line for each bad photo, naming it; none for the good ones.
  EXPECT_EQ(count(r.output, "stipple: error: "), 3u) << r.output;
  for (const char* bad : {"cut.png", "notes.jpg", "missing.png"}) {
    const auto lines = lines_with(r.output, "stipple: error: " + (in / bad).string() + ": ");
    EXPECT_EQ(lines.size(), 1u) << bad << "\n" << r.output;
  }
  EXPECT_NE(r.output.find("rendered 3 of 6 photos, 3 failed, "), std::string::npos) << r.output;
  // The good photos are written, the bad ones not at all, and no temporary file is left.
  const std::vector<std::string> expected{"horse.csv",  "horse.png",  "horse.svg",
                                          "rocket.csv", "rocket.png", "rocket.svg",
                                          "text.csv",   "text.png",   "text.svg"};
  EXPECT_EQ(files_in(out), expected);

  // -q keeps the errors and drops the rest.
  fs::remove_all(out);
  fs::create_directories(out);
  const auto quiet = run_stipple("render -q " + q(in / "cut.png") + " " + q(in / "horse.png") +
                                 fast + "-o " + q(out / "{stem}.svg"));
  EXPECT_EQ(quiet.exit_code, 5);
  EXPECT_EQ(quiet.output.rfind("stipple: error: " + (in / "cut.png").string() + ": ", 0), 0u)
      << quiet.output;
  EXPECT_EQ(count(quiet.output, "\n"), 1u) << quiet.output;
  EXPECT_EQ(files_in(out), std::vector<std::string>{"horse.svg"});
}

// A refused command line: exit 2, one line containing `fragment`, nothing written.
void expect_refused(const std::string& arguments, const std::string& fragment,
                    const fs::path& out) {
  const auto r = run_stipple(arguments);
  EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
  EXPECT_EQ(r.output.rfind("stipple: error: ", 0), 0u) << r.output;
  EXPECT_EQ(count(r.output, "\n"), 1u) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << arguments << "\n" << r.output;
  EXPECT_TRUE(files_in(out).empty()) << arguments;
}

TEST_F(Batch, CommandLinesThatWouldOverwriteAreRefused) {
  const std::string two = "render " + q(in / "horse.png") + " " + q(in / "text.png") + fast;
  // Several photos, a file name without a placeholder.
  expect_refused(two + "-o " + q(out / "art.svg"), "placeholder", out);
  expect_refused(two + "-o " + q(out / "{stem}.svg") + " --points " + q(out / "dots.csv"),
                 "--points", out);
  // Two photos of one name in two folders.
  fs::create_directories(in / "other");
  fs::copy_file(in / "horse.png", in / "other" / "horse.png");
  expect_refused("render " + q(in / "horse.png") + " " + q(in / "other" / "horse.png") + fast +
                     "-o " + q(out / "{stem}.svg"),
                 "the output of both " + (in / "horse.png").string() + " and " +
                     (in / "other" / "horse.png").string(),
                 out);
  // The same photo twice, and one file under two spellings.
  expect_refused("render " + q(in / "horse.png") + " " + q(in / "horse.png") + fast + "-o " +
                     q(out / "{stem}.svg"),
                 "the output of both", out);
  expect_refused(two + "-o " + q(out / "{stem}.svg") + " -o " + q(out / "." / "{stem}.svg"),
                 "written twice for " + (in / "horse.png").string(), out);
  // An output that is a photo: {dir}/{name} would overwrite it, as would the other photo's.
  expect_refused(two + "-o '{dir}/{name}'", "would overwrite the photo", out);
  expect_refused("render " + q(in / "horse.png") + fast + "-o " + q(in / "horse.png"),
                 "would overwrite the photo", out);
  // Bad patterns.
  expect_refused(two + "-o " + q(out / "{base}.svg"), "unknown placeholder {base}", out);
  expect_refused(two + "-o " + q(out / "{stem.svg"), "never closed", out);
  expect_refused(two + "-o " + q(out / "{stem}}.svg"), "closes no placeholder", out);
}

TEST_F(Batch, OnePhotoTakesPatternsAndPrintsAsBefore) {
  const auto r =
      run_stipple("render " + q(in / "horse.png") + fast + "-o " + q(out / "{stem}-{{1}}.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(files_in(out), std::vector<std::string>{"horse-{1}.svg"});
  EXPECT_EQ(count(r.output, " dots ("), 1u) << r.output;
  EXPECT_EQ(r.output.find("horse.png: "), std::string::npos) << "no prefix for one photo";
  EXPECT_EQ(r.output.find("rendered "), std::string::npos) << "no batch summary for one";
}

// Runs `command` with stdout and stderr on a new pseudo-terminal; returns what it printed
// and sets `exit_code`.
std::string run_on_terminal(const std::string& command, int& exit_code) {
  int master = -1;
  winsize size{};
  size.ws_col = 100;
  size.ws_row = 24;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, &size);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string output;
  if (pid < 0) return output;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(master, buffer, sizeof buffer);
    if (n <= 0) break;  // EIO once the child's side is closed
    output.append(buffer, std::size_t(n));
  }
  ::close(master);
  int status = 0;
  ::waitpid(pid, &status, 0);
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

TEST_F(Batch, TerminalShowsOneBarAcrossThePhotos) {
  int code = -1;
  const std::string output = run_on_terminal(std::string("'") + STIPPLE_BINARY + "' render " +
                                                 photos() + fast + " -o " + q(out / "{stem}.svg"),
                                             code);
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("0/3 ["), std::string::npos) << output;
  EXPECT_NE(output.find("2/3 ["), std::string::npos) << output;
  // The bar names the photos at work, and never is wider than the terminal.
  EXPECT_NE(output.find("horse.png "), std::string::npos) << output;
  std::size_t widest = 0, bars = 0;
  for (std::size_t at = output.find("\033[K"); at != std::string::npos;
       at = output.find("\033[K", at + 1)) {
    const std::size_t end = std::min(output.find_first_of("\r\n", at), output.size());
    const std::string line = output.substr(at + 3, end - at - 3);
    if (line.find("/3 [") == std::string::npos) continue;  // a clear before another line
    ++bars;
    widest = std::max(widest, line.size());
  }
  EXPECT_GE(bars, 4u);
  EXPECT_LT(widest, 100u);
  // The bar is cleared before the summary: the last line is the summary alone.
  const std::size_t last = output.rfind("rendered 3 of 3 photos, 0 failed, ");
  ASSERT_NE(last, std::string::npos) << output;
  EXPECT_TRUE(last == 0 || output[last - 1] == '\n' || output.substr(last - 4, 4) == "\r\033[K")
      << output;
  EXPECT_EQ(output.find("\033[", last), std::string::npos);
}

}  // namespace
}  // namespace stipple::test
