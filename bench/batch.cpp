// Figures for batches (issue 18): the 9 bundled photos (shared/images) to PNG + SVG + PDF each,
// as 9 `stipple render` commands one after another against one `stipple render` of all 9,
// timed in one run, best of 3 (or of argv[1]) rounds, the two taking turns in each round and
// swapping who goes first, so that the load of a shared machine falls on both alike. The
// times are those of the real command, process starts included, as a user runs it. It also
// checks that both ways write the same bytes.

#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;

extern char** environ;

namespace {

// Runs `arguments` (argv[0] is the program) and waits; exits the benchmark if it fails.
void run(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "bench_batch: cannot start %s\n", argv[0]);
    std::exit(1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_batch: %s failed (status %d)\n", argv[0], status);
    std::exit(1);
  }
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const char* formats[] = {".png", ".svg", ".pdf"};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU seconds (user + system) of the finished child processes so far.
double children_cpu() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Wall and CPU seconds of one way of rendering the photos.
struct Times {
  std::vector<double> wall, cpu;
};

template <class Way>
void measure(Way way, const std::vector<fs::path>& photos, const fs::path& out, Times& times) {
  const double cpu = children_cpu();
  times.wall.push_back(way(photos, out));
  times.cpu.push_back(children_cpu() - cpu);
}

double best(const std::vector<double>& values) {
  return *std::min_element(values.begin(), values.end());
}

// Nine commands, one photo each, one after another.
double separate(const std::vector<fs::path>& photos, const fs::path& out) {
  const auto start = std::chrono::steady_clock::now();
  for (const fs::path& photo : photos) {
    std::vector<std::string> command{STIPPLE_BINARY, "render", photo.string(), "-q"};
    for (const char* ext : formats) {
      command.push_back("-o");
      command.push_back((out / (photo.stem().string() + ext)).string());
    }
    run(command);
  }
  return seconds_since(start);
}

// One command, all the photos.
double batch(const std::vector<fs::path>& photos, const fs::path& out) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> command{STIPPLE_BINARY, "render", "-q"};
  for (const fs::path& photo : photos) command.push_back(photo.string());
  for (const char* ext : formats) {
    command.push_back("-o");
    command.push_back((out / (std::string("{stem}") + ext)).string());
  }
  run(command);
  return seconds_since(start);
}

std::string list(const std::vector<double>& times) {
  std::string text;
  for (double t : times) {
    char number[32];
    std::snprintf(number, sizeof number, "%s%.2f", text.empty() ? "" : ", ", t);
    text += number;
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::vector<fs::path> photos;
  for (const auto& entry : fs::directory_iterator(fs::path(STIPPLE_SHARED_DIR) / "images")) {
    const auto ext = entry.path().extension();
    if (ext == ".png" || ext == ".jpg") photos.push_back(entry.path());
  }
  std::sort(photos.begin(), photos.end());
  if (photos.empty()) {
    std::fprintf(stderr, "bench_batch: no photos in %s/images\n", STIPPLE_SHARED_DIR);
    return 1;
  }
  std::random_device rd;
  const fs::path root = fs::temp_directory_path() / ("stipple-bench-batch-" + std::to_string(rd()));
  const fs::path one = root / "separate", all = root / "batch";
  fs::create_directories(one);
  fs::create_directories(all);

  std::ifstream loadavg("/proc/loadavg");
  std::string load;
  std::getline(loadavg, load);
  std::printf("%zu photos to PNG + SVG + PDF, default preset; %d rounds; load average %s\n",
              photos.size(), rounds, load.c_str());
  Times separate_times, batch_times;
  for (int r = 0; r < rounds; ++r) {
    if (r % 2 == 0) {
      measure(separate, photos, one, separate_times);
      measure(batch, photos, all, batch_times);
    } else {
      measure(batch, photos, all, batch_times);
      measure(separate, photos, one, separate_times);
    }
  }

  std::size_t files = 0, different = 0;
  for (const fs::path& photo : photos) {
    for (const char* ext : formats) {
      const std::string name = photo.stem().string() + ext;
      ++files;
      if (read_file(one / name) != read_file(all / name)) {
        ++different;
        std::printf("differs: %s\n", name.c_str());
      }
    }
  }
  std::error_code ec;
  fs::remove_all(root, ec);

  std::printf("%zu separate commands: best %.2f s (%s), CPU best %.2f s (%s)\n", photos.size(),
              best(separate_times.wall), list(separate_times.wall).c_str(),
              best(separate_times.cpu), list(separate_times.cpu).c_str());
  std::printf("one batch command:     best %.2f s (%s), CPU best %.2f s (%s)\n",
              best(batch_times.wall), list(batch_times.wall).c_str(), best(batch_times.cpu),
              list(batch_times.cpu).c_str());
  std::printf("batch speedup: %.2fx (CPU: %.2fx less); outputs identical: %s (%zu files)\n",
              best(separate_times.wall) / best(batch_times.wall),
              best(separate_times.cpu) / best(batch_times.cpu), different ? "no" : "yes", files);
  return different ? 1 : 0;
}
