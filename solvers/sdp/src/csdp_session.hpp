#pragma once
// The process-wide side effects of one CSDP call, undone when the session ends:
//  - the working directory is a fresh private temporary directory holding a param.csdp written
//    from SdpOptions (CSDP's initparams() reads ./param.csdp and nothing else);
//  - file descriptor 1 (CSDP prints with printf) goes to a log file, unless the caller wants to
//    see CSDP's output.
// Sessions are serialised by a global mutex: chdir and fd 1 belong to the whole process.
#include <mutex>
#include <string>

#include "hysim/solvers/sdp.hpp"

namespace hysim::sdp_detail {

class CsdpSession {
 public:
  explicit CsdpSession(const SdpOptions& options);
  ~CsdpSession();
  CsdpSession(const CsdpSession&) = delete;
  CsdpSession& operator=(const CsdpSession&) = delete;

  /// Empty if the session is set up; otherwise why not (CSDP must not be called then).
  const std::string& failure() const { return failure_; }
  /// Restores stdout and the working directory and returns what CSDP printed.
  std::string finish();

 private:
  std::unique_lock<std::mutex> lock_;
  std::string failure_;
  std::string directory_;
  int saved_cwd_ = -1;
  int saved_stdout_ = -1;
  bool finished_ = false;
  bool redirected_ = false;
};

}  // namespace hysim::sdp_detail
