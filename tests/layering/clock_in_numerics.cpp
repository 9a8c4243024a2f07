// A numerics file that reads the wall clock (the layering test's second
// case; never compiled). A comment may say steady_clock; the code below may not.
#include <chrono>

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
