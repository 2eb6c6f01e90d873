#include "certificate/certificate_pdf.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "base/errors.h"

extern char** environ;

namespace incal {
namespace {

namespace fs = std::filesystem;

// A scratch folder removed on every way out.
struct Scratch {
  Scratch() {
    std::string t = (fs::temp_directory_path() / "incal-pdf-XXXXXX").string();
    if (!::mkdtemp(&t[0])) throw OutputError(t + ": cannot create a temporary folder for certificate.pdf");
    path = t;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

// Runs argv with its output to /dev/null; its exit status, or -1 when it
// had to be killed after `limit`.
int Run(const std::vector<std::string>& argv, std::chrono::seconds limit) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return 127;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    if (done < 0) return 128;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

std::string FindChromium() {
  if (const char* e = std::getenv("INCAL_CHROMIUM")) return e;
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

std::optional<std::string> PrintToPdf(const std::string& html) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) return std::nullopt;
  Scratch dir;
  const fs::path page = dir.path / "certificate.html", pdf = dir.path / "certificate.pdf";
  std::ofstream(page) << html;
  const int code = Run({chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
                        "--user-data-dir=" + (dir.path / "profile").string(), "--print-to-pdf=" + pdf.string(),
                        "file://" + page.string()},
                       std::chrono::seconds(120));
  std::ifstream in(pdf, std::ios::binary);
  if (code != 0 || !in)
    throw OutputError("certificate.pdf: " + chromium + " --print-to-pdf " +
                      (code < 0 ? std::string("took more than two minutes and was stopped")
                                : "failed (exit " + std::to_string(code) + ")") +
                      "; set INCAL_CHROMIUM= (empty) to write the certificate without its PDF");
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace incal
