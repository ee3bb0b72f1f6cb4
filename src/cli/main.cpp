#include <cstdio>
int main() { std::puts("plumb"); return 0; }
