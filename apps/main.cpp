// oredem command-line program: `oredem <command> [options]`.
#include <cstdio>
#include <string>

int main(int argc, char* argv[]) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: oredem <command> [options]\n");
    return 2;
  }
  std::fprintf(stderr, "oredem: unknown command '%s'\n", argv[1]);
  return 2;
}
