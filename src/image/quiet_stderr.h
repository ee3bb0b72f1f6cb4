// Decoder libraries that print on stderr. libpng's default error handler (which
// OpenImageIO 2.4 keeps for reading) prints "libpng error: IDAT: ..." itself before
// OpenImageIO turns the same failure into an error message; plumb then says it again, as its
// one error line (docs/VERDICTS.md "Verdicts fail closed": one line naming the file). So stderr
// (descriptor 2) is pointed at /dev/null while an image is decoded: the library's own
// words reach the user through the InputError, once.
#pragma once

namespace plumb {

// While one exists, descriptor 2 writes to /dev/null. Nests and may be held by several
// threads at once (the cube faces decode in parallel): the first one in redirects, the
// last one out restores. Decoding is the only work in flight while images load, so no
// message of plumb's own is lost; warnings are collected and printed afterwards.
class QuietStderr {
  public:
    QuietStderr();
    ~QuietStderr();
    QuietStderr(const QuietStderr &) = delete;
    QuietStderr &operator=(const QuietStderr &) = delete;
};

}  // namespace plumb
