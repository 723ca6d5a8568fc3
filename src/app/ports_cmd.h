// `kenban ports`: the MIDI ports there are (inputs to follow, outputs to send or sound to), with
// the number and name by which --input, --port and --sound take them, and the USB MIDI devices
// connected, by vendor and product.
#pragma once
#include <string>

namespace CLI {
class App;
}

namespace kenban::app {

struct PortsArgs {
  std::string api = "default";  // default (ALSA, else JACK), alsa or jack
  bool json = false;
};

CLI::App* addPortsCommand(CLI::App& app, PortsArgs& a);
// Prints the lists; throws InputError on a bad --api (exit status 2). A MIDI system that cannot be
// opened is said in words, not an error: there may just be none on this computer.
int runPorts(const PortsArgs& a);

}  // namespace kenban::app
