// main() of every test executable: Catch2's, with two warnings always on, so that nothing can pass
// without having run (tests/CMakeLists.txt):
//  - NoTests: a filter that matches no test case exits non-zero (Catch2's default is 0, "No tests
//    ran", which ctest would report as passed);
//  - NoAssertions: a test case or section that asserts nothing fails. A case that cannot run in a
//    build prints the skip marker instead (support/allocation_counter.hpp), which ctest reports as
//    skipped whatever the exit code.
// Catch2 2.13 takes only one -w on its command line, so they are set here.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

int main(int argc, char* argv[]) {
  Catch::Session session;
  if (const int rc = session.applyCommandLine(argc, argv); rc != 0) return rc;
  Catch::ConfigData& config = session.configData();
  config.warnings = static_cast<Catch::WarnAbout::What>(config.warnings | Catch::WarnAbout::NoTests |
                                                        Catch::WarnAbout::NoAssertions);
  return session.run();
}
