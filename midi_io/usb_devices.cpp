// USB MIDI device names and hot-plug through libusb-1.0 (see usb_devices.h).
// Sections: common, with libusb (listing, hot-plug), without libusb.
#include "midi_io/usb_devices.h"

#include <cstdio>
#include <system_error>
#include <thread>

#if KENBAN_HAVE_LIBUSB
#include <libusb.h>
#endif

namespace kenban::midi {

// --- common ------------------------------------------------------------------------------------
bool isUsbMidi(std::span<const UsbInterfaceClass> interfaces) {
  for (const UsbInterfaceClass& i : interfaces) {
    if (i.interfaceClass == 1 && i.interfaceSubClass == 3) return true;
  }
  return false;
}

std::string UsbMidiDevice::label() const {
  if (!vendor.empty() && !product.empty()) return vendor + " " + product;
  if (!product.empty()) return product;
  char hex[16];
  std::snprintf(hex, sizeof hex, "%04x:%04x", vendorId, productId);
  return vendor.empty() ? std::string(hex) : vendor + " " + hex;
}

#if KENBAN_HAVE_LIBUSB
// --- with libusb: listing ----------------------------------------------------------------------
namespace {

std::vector<UsbInterfaceClass> interfaceClasses(libusb_device* dev, std::uint8_t configurations) {
  std::vector<UsbInterfaceClass> out;
  for (std::uint8_t c = 0; c < configurations; ++c) {
    libusb_config_descriptor* cfg = nullptr;
    if (libusb_get_config_descriptor(dev, c, &cfg) != LIBUSB_SUCCESS || !cfg) continue;
    for (int i = 0; i < cfg->bNumInterfaces; ++i) {
      const libusb_interface& itf = cfg->interface[i];
      for (int a = 0; a < itf.num_altsetting; ++a) {
        out.push_back({itf.altsetting[a].bInterfaceClass, itf.altsetting[a].bInterfaceSubClass});
      }
    }
    libusb_free_config_descriptor(cfg);
  }
  return out;
}

std::string stringDescriptor(libusb_device_handle* h, std::uint8_t index) {
  if (!h || index == 0) return {};
  unsigned char buf[256];
  const int n = libusb_get_string_descriptor_ascii(h, index, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n)) : std::string();
}

}  // namespace

UsbScan listUsbMidiDevices() {
  UsbScan scan;
  scan.supported = true;
  libusb_context* ctx = nullptr;
  if (const int r = libusb_init(&ctx); r != LIBUSB_SUCCESS) {
    // No USB bus here (a container, a machine without usbfs): nothing is connected.
    scan.status = Status::error(std::string("libusb: ") + libusb_strerror(static_cast<libusb_error>(r)));
    return scan;
  }
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(ctx, &list);
  if (count < 0) {
    scan.status = Status::error(std::string("libusb: ") + libusb_strerror(static_cast<libusb_error>(count)));
    libusb_exit(ctx);
    return scan;
  }
  for (ssize_t i = 0; i < count; ++i) {
    libusb_device* dev = list[i];
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(dev, &d) != LIBUSB_SUCCESS) continue;
    const std::vector<UsbInterfaceClass> classes = interfaceClasses(dev, d.bNumConfigurations);
    if (!isUsbMidi(classes)) continue;
    UsbMidiDevice m;
    m.vendorId = d.idVendor;
    m.productId = d.idProduct;
    m.bus = libusb_get_bus_number(dev);
    m.address = libusb_get_device_address(dev);
    libusb_device_handle* h = nullptr;
    if (libusb_open(dev, &h) == LIBUSB_SUCCESS) {  // fails without permission: names stay hex
      m.vendor = stringDescriptor(h, d.iManufacturer);
      m.product = stringDescriptor(h, d.iProduct);
      libusb_close(h);
    }
    scan.devices.push_back(std::move(m));
  }
  libusb_free_device_list(list, 1);
  libusb_exit(ctx);
  return scan;
}

// --- with libusb: hot-plug ---------------------------------------------------------------------
struct UsbHotplugWatch::Impl {
  libusb_context* ctx = nullptr;
  libusb_hotplug_callback_handle handle = 0;
  std::atomic<bool> stop{false};
  std::thread thread;
};

namespace {

int LIBUSB_CALL onHotplug(libusb_context*, libusb_device*, libusb_hotplug_event, void* user) {
  static_cast<std::atomic<std::uint64_t>*>(user)->fetch_add(1, std::memory_order_acq_rel);
  return 0;  // stay registered
}

}  // namespace

UsbHotplugWatch::UsbHotplugWatch() = default;
UsbHotplugWatch::~UsbHotplugWatch() { stop(); }

bool UsbHotplugWatch::running() const { return impl_ != nullptr; }

Status UsbHotplugWatch::start() {
  if (impl_) return {};
  auto impl = std::make_unique<Impl>();
  if (const int r = libusb_init(&impl->ctx); r != LIBUSB_SUCCESS) {
    return Status::error(std::string("USB hot-plug: libusb: ") +
                         libusb_strerror(static_cast<libusb_error>(r)));
  }
  if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
    libusb_exit(impl->ctx);
    return Status::error("USB hot-plug: not supported on this platform");
  }
  const int r = libusb_hotplug_register_callback(
      impl->ctx,
      static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED |
                                        LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
      static_cast<libusb_hotplug_flag>(0), LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY,
      LIBUSB_HOTPLUG_MATCH_ANY, onHotplug, &generation_, &impl->handle);
  if (r != LIBUSB_SUCCESS) {
    libusb_exit(impl->ctx);
    return Status::error(std::string("USB hot-plug: ") + libusb_strerror(static_cast<libusb_error>(r)));
  }
  Impl* p = impl.get();
  try {
    impl->thread = std::thread([p] {
      while (!p->stop.load(std::memory_order_acquire)) {
        timeval tv{0, 100000};
        libusb_handle_events_timeout_completed(p->ctx, &tv, nullptr);
      }
    });
  } catch (const std::system_error&) {
    libusb_hotplug_deregister_callback(impl->ctx, impl->handle);
    libusb_exit(impl->ctx);
    return Status::error("USB hot-plug: cannot start its thread");
  }
  impl_ = std::move(impl);
  return {};
}

void UsbHotplugWatch::stop() {
  if (!impl_) return;
  impl_->stop.store(true, std::memory_order_release);
  libusb_hotplug_deregister_callback(impl_->ctx, impl_->handle);  // also wakes the event loop
  if (impl_->thread.joinable()) impl_->thread.join();
  libusb_exit(impl_->ctx);
  impl_.reset();
}

#else
// --- without libusb ----------------------------------------------------------------------------
UsbScan listUsbMidiDevices() {
  UsbScan scan;
  scan.status = Status::error("no USB support built (configure with KENBAN_WITH_USB=ON and libusb-1.0)");
  return scan;
}

struct UsbHotplugWatch::Impl {};
UsbHotplugWatch::UsbHotplugWatch() = default;
UsbHotplugWatch::~UsbHotplugWatch() = default;
bool UsbHotplugWatch::running() const { return false; }
Status UsbHotplugWatch::start() { return Status::error("USB hot-plug: no USB support built"); }
void UsbHotplugWatch::stop() {}
#endif

}  // namespace kenban::midi
