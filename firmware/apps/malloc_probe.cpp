// exoleg firmware: must NOT link. The linker script has no heap and no image provides _sbrk,
// so anything that reaches malloc fails at link time; scripts/ci/fw.sh checks that it does.
#include <cstdlib>

int main() {
  void* volatile p = std::malloc(16);
  return p == nullptr ? 1 : 0;
}
