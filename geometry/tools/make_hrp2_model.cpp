// Placeholder while the generator is being written (replaced in this session).
#include <iostream>
int main() {
  std::cerr << "clearstep_make_hrp2: not built yet\n";
  return 4;
}
