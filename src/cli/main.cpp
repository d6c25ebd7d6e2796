// ccflutter command line (placeholder until the subcommands land).
#include <cstdio>
int main() { std::puts("ccflutter"); return 0; }
