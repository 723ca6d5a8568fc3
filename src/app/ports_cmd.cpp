#include "app/ports_cmd.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/common.h"
#include "midi_io/midi_ports.h"
#include "midi_io/usb_devices.h"

namespace kenban::app {

CLI::App* addPortsCommand(CLI::App& app, PortsArgs& a) {
  CLI::App* sub = app.add_subcommand(
      "ports", "List the MIDI ports (inputs a keyboard plays into, outputs kenban can send to) with their "
               "numbers and names, and the USB MIDI devices connected");
  sub->add_option("--api", a.api, "MIDI system: default (ALSA, else JACK), alsa or jack");
  sub->add_flag("--json", a.json, "Print the lists as JSON");
  return sub;
}

int runPorts(const PortsArgs& a) {
  const std::optional<midi::MidiApi> api = midi::parseMidiApi(a.api);
  if (!api) throw InputError("--api '" + a.api + "': must be default, alsa or jack");
  const midi::PortList in = midi::listPorts(midi::PortDirection::Source, *api);
  const midi::PortList out = midi::listPorts(midi::PortDirection::Destination, *api);
  const midi::UsbScan usb = midi::listUsbMidiDevices();
  if (a.json) {
    auto list = [](const midi::PortList& l) {
      return nlohmann::json{{"api", midi::midiApiName(l.api)}, {"ok", l.status.ok()},
                            {"message", l.status.message()}, {"ports", l.names}};
    };
    nlohmann::json devices = nlohmann::json::array();
    for (const midi::UsbMidiDevice& d : usb.devices) {
      devices.push_back({{"vendor_id", d.vendorId}, {"product_id", d.productId}, {"vendor", d.vendor},
                         {"product", d.product}, {"label", d.label()}, {"bus", d.bus}, {"address", d.address}});
    }
    std::cout << nlohmann::json{{"inputs", list(in)}, {"outputs", list(out)},
                                {"usb", {{"supported", usb.supported}, {"ok", usb.status.ok()},
                                         {"message", usb.status.message()}, {"devices", devices}}}}
                     .dump(2)
              << "\n";
    return kExitOk;
  }
  auto print = [](const char* title, const midi::PortList& l) {
    std::cout << title << " (" << midi::midiApiName(l.api) << ")";
    if (!l.status.ok()) {
      std::cout << ": " << l.status.message() << "\n";
      return;
    }
    std::cout << ":" << (l.names.empty() ? " none\n" : "\n");
    for (std::size_t i = 0; i < l.names.size(); ++i) std::cout << "  " << i << "  " << l.names[i] << "\n";
  };
  print("MIDI inputs, for kenban follow --input", in);
  print("MIDI outputs, for kenban send --port and follow --sound", out);
  std::cout << "USB MIDI devices";
  if (!usb.supported) {
    std::cout << ": not listed (built without libusb)\n";
  } else if (!usb.status.ok()) {
    std::cout << ": " << usb.status.message() << "\n";
  } else {
    std::cout << ":" << (usb.devices.empty() ? " none connected\n" : "\n");
    for (const midi::UsbMidiDevice& d : usb.devices) {
      std::cout << "  " << d.label() << " (bus " << d.bus << ", address " << d.address << ")\n";
    }
  }
  return kExitOk;
}

}  // namespace kenban::app
