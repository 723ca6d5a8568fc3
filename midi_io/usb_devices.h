// USB MIDI devices through libusb-1.0: their names (for the port list and messages) and a hot-plug
// watch that tells the live input to rescan its ports at once. Built only with KENBAN_WITH_USB;
// otherwise the same functions answer "no USB support built". Sections: devices, hot-plug.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "midi_io/status.h"

namespace kenban::midi {

// --- devices -----------------------------------------------------------------------------------
struct UsbInterfaceClass {
  std::uint8_t interfaceClass = 0;     // bInterfaceClass: 1 = audio
  std::uint8_t interfaceSubClass = 0;  // bInterfaceSubClass: 3 = MIDI streaming
};

// True when one of a device's interfaces (all configurations and alternate settings) is USB MIDI
// streaming: class 1 (audio), subclass 3.
bool isUsbMidi(std::span<const UsbInterfaceClass> interfaces);

struct UsbMidiDevice {
  std::uint16_t vendorId = 0;
  std::uint16_t productId = 0;
  std::string vendor;   // iManufacturer string, empty when it cannot be read
  std::string product;  // iProduct string, empty when it cannot be read
  int bus = 0;
  int address = 0;
  // "Vendor Product", or what is known of it, else "vvvv:pppp" in hex.
  std::string label() const;
};

struct UsbScan {
  Status status;                       // why the scan could not run (then `devices` is empty)
  bool supported = false;              // built with libusb
  std::vector<UsbMidiDevice> devices;  // USB MIDI devices now connected
};

// The connected USB MIDI devices. Without USB devices or permission the list is just empty.
UsbScan listUsbMidiDevices();

// --- hot-plug ----------------------------------------------------------------------------------
// Counts USB arrivals and departures on its own thread (libusb event handling, 100 ms slices).
// generation() changes after each one; the live input rescans when it sees a new value.
class UsbHotplugWatch {
 public:
  UsbHotplugWatch();
  ~UsbHotplugWatch();
  UsbHotplugWatch(const UsbHotplugWatch&) = delete;
  UsbHotplugWatch& operator=(const UsbHotplugWatch&) = delete;

  // Starts watching; an error when libusb, or hot-plug on this platform, is not available.
  Status start();
  void stop();
  bool running() const;
  std::uint64_t generation() const { return generation_.load(std::memory_order_acquire); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<std::uint64_t> generation_{0};
};

}  // namespace kenban::midi
