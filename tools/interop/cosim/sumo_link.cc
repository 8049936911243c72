#include "tools/interop/cosim/sumo_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <libsumo/libtraci.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

extern char** environ;

namespace utm::cosim {

namespace {

/// A loopback port that was free a moment ago (SUMO binds it right after).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("cannot create a socket to find a free port");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot find a free TCP port");
  }
  ::close(fd);
  return ntohs(addr.sin_port);
}

std::string fmtDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

SumoLink::SumoLink(const SumoLinkOptions& options) : options_(options) {
  if (!(options_.step_length > 0.0) || !std::isfinite(options_.step_length)) {
    throw std::invalid_argument("SUMO step length must be > 0 (got " +
                                fmtDouble(options_.step_length) + ")");
  }
  if (options_.config.empty() || !std::filesystem::is_regular_file(options_.config)) {
    throw std::invalid_argument("SUMO configuration '" + options_.config + "' does not exist");
  }
  if (!(options_.connect_timeout_s > 0.0)) {
    throw std::invalid_argument("connect timeout must be > 0 (got " +
                                fmtDouble(options_.connect_timeout_s) + ")");
  }
  // A vanished SUMO must surface as an exception, not kill us with SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  // SUMO warns about XML validation without SUMO_HOME; Debian installs it here.
  if (std::getenv("SUMO_HOME") == nullptr && std::filesystem::is_directory("/usr/share/sumo")) {
    ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
  }
  port_ = freePort();
  std::vector<std::string> argv = {options_.binary,
                                   "-c",
                                   options_.config,
                                   "--remote-port",
                                   std::to_string(port_),
                                   "--step-length",
                                   fmtDouble(options_.step_length),
                                   "--no-step-log",
                                   "true",
                                   "--duration-log.disable",
                                   "true"};
  argv.insert(argv.end(), options_.extra_args.begin(), options_.extra_args.end());
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const int rc = posix_spawnp(&pid_, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start '" + options_.binary + "': " + std::strerror(rc));
  }
  // libtraci retries once per second; SUMO usually listens within ~0.1 s of starting.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.connect_timeout_s);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  while (!connected_) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("SUMO ('" + options_.binary + " -c " + options_.config +
                               "') exited before accepting the connection");
    }
    try {
      libtraci::Simulation::init(port_, 1, "127.0.0.1");
      connected_ = true;
    } catch (const std::exception& e) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        pid_ = -1;
        throw std::runtime_error("cannot connect to SUMO on port " + std::to_string(port_) + ": " +
                                 e.what());
      }
    }
  }
  const double dt = DeltaT();
  if (std::abs(dt - options_.step_length) > 1e-9) {
    Close();
    throw std::runtime_error("SUMO runs with step length " + fmtDouble(dt) + " s, expected " +
                             fmtDouble(options_.step_length) + " s");
  }
}

SumoLink::~SumoLink() {
  Close();
  if (pid_ > 0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
}

void SumoLink::Close() {
  if (!connected_) return;
  connected_ = false;
  try {
    libtraci::Simulation::close();
  } catch (const std::exception&) {
    // SUMO already gone: nothing left to close.
  }
}

double SumoLink::Time() { return libtraci::Simulation::getTime(); }

double SumoLink::DeltaT() { return libtraci::Simulation::getDeltaT(); }

void SumoLink::Step() {
  try {
    libtraci::Simulation::step();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("SUMO step failed: ") + e.what());
  }
}

std::optional<Vec3> SumoLink::VehiclePosition(const std::string& id) {
  try {
    const libsumo::TraCIPosition p = libtraci::Vehicle::getPosition(id, true);
    return Vec3(p.x, p.y, p.z == libsumo::INVALID_DOUBLE_VALUE ? 0.0 : p.z);
  } catch (const libsumo::TraCIException&) {
    return std::nullopt;  // not (or no longer) in the network
  }
}

std::vector<std::string> SumoLink::VehicleIds() { return libtraci::Vehicle::getIDList(); }

void SumoLink::ShowDrone(const std::string& id, const Vec3& p) {
  if (!shown_.count(id)) {
    libtraci::POI::add(id, p.x(), p.y(), libsumo::TraCIColor(255, 40, 40, 255), options_.poi_type,
                       options_.poi_layer, "", 2.0, 2.0, 0.0);
    shown_.insert(id);
  } else {
    libtraci::POI::setPosition(id, p.x(), p.y());
  }
  libtraci::POI::setParameter(id, "altitude", fmtDouble(p.z()));
}

void SumoLink::HideDrone(const std::string& id) {
  if (!shown_.erase(id)) return;
  libtraci::POI::remove(id, options_.poi_layer);
}

std::optional<Vec3> SumoLink::PoiPosition(const std::string& id) {
  if (!shown_.count(id)) return std::nullopt;
  const libsumo::TraCIPosition p = libtraci::POI::getPosition(id);
  const std::string alt = libtraci::POI::getParameter(id, "altitude");
  return Vec3(p.x, p.y, alt.empty() ? 0.0 : std::stod(alt));
}

}  // namespace utm::cosim
