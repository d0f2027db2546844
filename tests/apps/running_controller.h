#pragma once
/// @file
/// Starts hoptune-controller on a free loopback port (it binds port 0 and
/// prints the port it got, so no two test runs can collide) and gives the
/// address to send frames to.

#include <memory>
#include <string>
#include <vector>

#include "child_process.h"
#include "robot/udp_link.h"

namespace hoptune::apps::test {

/// Kenken's robot limits file, which every run of hoptune-controller in the
/// tests passes with --limits (the installed default does not exist here).
inline std::string robotLimitsFile() { return inTree("config/kenken_robot_limits.yaml"); }

struct RunningController {
  std::unique_ptr<ChildProcess> process;
  robot::UdpPeer address;
};

/// `hoptune-controller --params HW --limits <Kenken's> --listen 127.0.0.1:0
/// <extra...>`; fails
/// the test (fatal) when it does not report a port within 10 s.
inline RunningController startController(const std::string& hardware_file,
                                         const std::vector<std::string>& extra,
                                         StderrTo stderr_to = StderrTo::kFile) {
  std::vector<std::string> args = {HOPTUNE_CONTROLLER_BINARY, "--params", hardware_file,
                                   "--limits", robotLimitsFile(), "--listen", "127.0.0.1:0"};
  args.insert(args.end(), extra.begin(), extra.end());
  RunningController c;
  c.process = std::make_unique<ChildProcess>(args, stderr_to);
  const std::string marker = "listening on 127.0.0.1:";
  for (int i = 0; i < 5; ++i) {
    const std::string line = c.process->readLine(10.0);
    const std::size_t at = line.find(marker);
    if (at == std::string::npos) continue;
    const std::size_t start = at + marker.size();
    c.address = robot::UdpPeer{
        0x7F000001u,
        static_cast<std::uint16_t>(std::stoi(line.substr(start, line.find(' ', start) - start)))};
    return c;
  }
  ADD_FAILURE() << "hoptune-controller did not start: " << c.process->output()
                << c.process->errors();
  return c;
}

}  // namespace hoptune::apps::test
