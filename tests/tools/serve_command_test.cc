// `utm serve` option checks: every number is converted with a range check, and a bad value
// exits 2 with a message naming the option before the scenario is loaded. The scenario path
// does not exist, so a value that wrongly passed would end in a load error, not in a server
// waiting for clients.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Case {
  const char* name;
  const char* args;
  const char* error;  ///< expected in stderr
};

class ServeOptionTest : public ::testing::TestWithParam<Case> {};

TEST_P(ServeOptionTest, BadValueExitsTwoNamingTheOption) {
  const fs::path err = fs::temp_directory_path() /
                       ("utm_serve_" + std::to_string(::getpid()) + "_" + GetParam().name);
  const std::string cmd = std::string(UTM_BINARY) + " serve /nonexistent/scenario.pbtxt " +
                          GetParam().args + " >/dev/null 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  std::ostringstream text;
  text << std::ifstream(err).rdbuf();
  fs::remove(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << text.str();
  EXPECT_NE(text.str().find(GetParam().error), std::string::npos) << text.str();
}

INSTANTIATE_TEST_SUITE_P(
    Serve, ServeOptionTest,
    ::testing::Values(
        Case{"idle_word", "--idle-timeout abc",
             "--idle-timeout: expected a number of seconds in [0, 86400], got 'abc'"},
        Case{"idle_negative", "--idle-timeout -1", "got '-1'"},
        Case{"idle_nan", "--idle-timeout nan", "got 'nan'"},
        Case{"idle_huge", "--idle-timeout 1e400", "got '1e400'"},
        Case{"port_big", "--port 65536",
             "--port: expected a whole number in [0, 65535], got '65536'"},
        Case{"port_fraction", "--port 8813.5", "got '8813.5'"},
        Case{"port_overflow", "--port 99999999999999999999", "got '99999999999999999999'"},
        Case{"clients_zero", "--num-clients 0",
             "--num-clients: expected a whole number in [1, 64], got '0'"},
        Case{"send_buffer_small", "--max-send-buffer 10",
             "--max-send-buffer: expected a whole number in [1024, 1073741824], got '10'"},
        Case{"message_timeout_zero", "--message-timeout 0",
             "utm serve: error: TraCI message_timeout_s must be in (0, 86400] s"},
        Case{"max_clients_below_num_clients", "--num-clients 4 --max-clients 2",
             "utm serve: error: TraCI max_clients must be in [num_clients, 4096], got 2"},
        Case{"receive_below_message", "--max-message-bytes 100000 --max-receive-buffer 1000",
             "utm serve: error: TraCI max_receive_buffer_bytes must be in [100000, "}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
