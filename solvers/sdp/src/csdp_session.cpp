#include "csdp_session.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace hysim::sdp_detail {
namespace {

std::mutex& csdp_mutex() {
  static std::mutex mutex;
  return mutex;
}

std::string errno_text() { return std::strerror(errno); }

// Every key CSDP 6.x's initparams() understands, so that nothing is left to its defaults by accident.
std::string param_file_text(const SdpOptions& o) {
  return fmt::format(
      "axtol={:.17g}\natytol={:.17g}\nobjtol={:.17g}\npinftol={:.17g}\ndinftol={:.17g}\nmaxiter={}\n"
      "minstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\ntweakgap=0\naffine=0\n"
      "printlevel={}\nperturbobj=1\nfastmode=0\n",
      o.axtol, o.atytol, o.objtol, o.pinftol, o.dinftol, o.max_iterations, o.print_level);
}

}  // namespace

CsdpSession::CsdpSession(const SdpOptions& options) : lock_(csdp_mutex()) {
  std::error_code ec;
  const std::filesystem::path base = std::filesystem::temp_directory_path(ec);
  if (ec) {
    failure_ = "no temporary directory: " + ec.message();
    return;
  }
  std::string pattern = (base / "hysim-csdp-XXXXXX").string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr) {
    failure_ = fmt::format("cannot create a private directory {}: {}", pattern, errno_text());
    return;
  }
  directory_ = buffer.data();
  {
    std::ofstream param(std::filesystem::path(directory_) / "param.csdp");
    param << param_file_text(options);
    if (!param) {
      failure_ = "cannot write param.csdp in " + directory_;
      return;
    }
  }
  saved_cwd_ = ::open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (saved_cwd_ < 0) {
    failure_ = "cannot remember the working directory: " + errno_text();
    return;
  }
  if (::chdir(directory_.c_str()) != 0) {
    failure_ = fmt::format("cannot enter {}: {}", directory_, errno_text());
    return;
  }
  if (!options.print_solver_output) {
    std::fflush(stdout);
    saved_stdout_ = ::dup(STDOUT_FILENO);
    const int log = ::open("csdp.log", O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (saved_stdout_ < 0 || log < 0 || ::dup2(log, STDOUT_FILENO) < 0) {
      failure_ = "cannot redirect CSDP's output: " + errno_text();
      if (log >= 0) ::close(log);
      return;
    }
    ::close(log);
    redirected_ = true;
  }
}

std::string CsdpSession::finish() {
  if (finished_) return {};
  finished_ = true;
  std::string log;
  if (redirected_) {
    std::fflush(stdout);
    ::dup2(saved_stdout_, STDOUT_FILENO);
    redirected_ = false;
    std::ifstream in(std::filesystem::path(directory_) / "csdp.log");
    std::ostringstream text;
    text << in.rdbuf();
    log = text.str();
  }
  if (saved_stdout_ >= 0) ::close(saved_stdout_);
  saved_stdout_ = -1;
  if (saved_cwd_ >= 0) {
    if (::fchdir(saved_cwd_) != 0) std::fprintf(stderr, "hysim::sdp: cannot return to the working directory: %s\n", std::strerror(errno));
    ::close(saved_cwd_);
    saved_cwd_ = -1;
  }
  if (!directory_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(directory_, ec);
  }
  return log;
}

CsdpSession::~CsdpSession() { finish(); }

}  // namespace hysim::sdp_detail
