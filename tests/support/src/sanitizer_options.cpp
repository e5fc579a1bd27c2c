// Default sanitizer options for every test binary (the runtimes look these functions up at
// start; ASAN_OPTIONS & co. in the environment still override them). Any report fails the
// test: ASan halts on the first error and treats leaks as errors, UBSan does not recover
// (-fno-sanitize-recover=all), TSan halts on the first race.
#include <sanitizer/common_interface_defs.h>

extern "C" {

// NOLINTBEGIN(bugprone-reserved-identifier): names fixed by the sanitizer runtimes.
const char* __asan_default_options();
const char* __asan_default_options() {
  // detect_stack_use_after_return is left off: its fake stacks break death tests (clone()).
  // verify_asan_link_order=0: the USB tests preload umockdev's library, which then comes
  // before ASan's runtime in the list; ASan still intercepts what it must.
  return "halt_on_error=1:detect_leaks=1:"
         "check_initialization_order=1:strict_init_order=1:verify_asan_link_order=0";
}
const char* __ubsan_default_options();
const char* __ubsan_default_options() {
  return "halt_on_error=1:print_stacktrace=1";
}
const char* __tsan_default_options();
const char* __tsan_default_options() {
  return "halt_on_error=1:second_deadlock_stack=1";
}
const char* __tsan_default_suppressions();
const char* __tsan_default_suppressions() {
  // GLib (and so GIO, GObject, Aravis and umockdev, built on it) synchronises its threads with raw
  // futexes, which ThreadSanitizer cannot see, so the memory its interceptors watch on
  // GLib's behalf (eventfd wake-ups, socket reads into stream buffers) looks unsynchronised.
  // Our own code stays fully checked; only interceptor calls made from these libraries are
  // not. libudev (under libusb's hotplug monitor) seeds its hash tables unsynchronised.
  return "called_from_lib:libglib-2.0.so.0\n"
         "called_from_lib:libgio-2.0.so.0\n"
         "called_from_lib:libgobject-2.0.so.0\n"
         "called_from_lib:libaravis-0.8.so.0\n"
         "called_from_lib:libumockdev.so.0\n"
         "called_from_lib:libumockdev-preload.so.0\n"
         "called_from_lib:libudev.so.1\n"
         "race:libglib-2.0.so.0\n"
         "race:libgio-2.0.so.0\n"
         "race:libgobject-2.0.so.0\n"
         "race:libaravis-0.8.so.0\n"
         "race:libumockdev.so.0\n"
         "race:libumockdev-preload.so.0\n"
         "race:libudev.so.1\n"
         // OpenCV reads some images through its GDAL plugin, which takes its own mutexes in an
         // order that is not lfr's (as in tests/support/tsan.supp for the lfr program).
         "deadlock:CPLAcquireMutex\n"
         "called_from_lib:libgdal.so\n"
         // Mesa's llvmpipe (the GLES renderer's tests on CI) hands its fences' mutexes between
         // its rasteriser threads and the caller inside the driver, which is not instrumented
         // (as in tests/support/tsan.supp for the lfr program).
         "race:swrast_dri\n"
         "race:libgallium\n";
}
// NOLINTEND(bugprone-reserved-identifier)

}  // extern "C"
