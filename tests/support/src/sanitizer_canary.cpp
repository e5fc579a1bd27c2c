// Deliberately broken code, one bug per mode. In a sanitizer build, ctest expects each mode
// to be caught and to fail: proof that a real report would fail the test suite too.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <thread>

namespace {

volatile int g_sink = 0;

int heap_overflow() {
  char* p = new char[8];
  std::memset(p, 0, 8);
  const volatile int index = 8;
  const int v = p[index];  // one past the end
  delete[] p;
  return v;
}

int leak() {
  void* volatile p = std::malloc(64);
  p = nullptr;
  return 0;
}

int signed_overflow() {
  volatile int big = std::numeric_limits<int>::max();
  const int wrapped = big + 1;  // undefined behaviour
  return wrapped == 0 ? 1 : 0;
}

int data_race() {
  int shared = 0;
  std::thread t([&shared] {
    for (int i = 0; i < 1000; ++i) {
      ++shared;
    }
  });
  for (int i = 0; i < 1000; ++i) {
    ++shared;
  }
  t.join();
  g_sink = shared;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: sanitizer_canary heap-overflow|leak|signed-overflow|data-race\n");
    return 2;
  }
  const char* mode = argv[1];
  if (std::strcmp(mode, "heap-overflow") == 0) {
    return heap_overflow();
  }
  if (std::strcmp(mode, "leak") == 0) {
    return leak();
  }
  if (std::strcmp(mode, "signed-overflow") == 0) {
    return signed_overflow();
  }
  if (std::strcmp(mode, "data-race") == 0) {
    return data_race();
  }
  return 2;
}
