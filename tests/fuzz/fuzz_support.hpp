#pragma once
// What every fuzz harness shares: the documented error path of a parser ends an input quietly; any
// other exception, a broken property or a sanitizer report is a failure (abort), in libFuzzer and in
// the replay driver alike.
#include <cxxabi.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <typeinfo>

namespace cubeswarm::fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz harness failure: %s\n", what.c_str());
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

inline std::string type_name(const std::exception& e) {
  int status = 0;
  const std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status),
                                                    std::free);
  return status == 0 ? name.get() : typeid(e).name();
}

/// Runs `parse`; an exception of one of the `Documented` types (the parser's contract) is the expected
/// answer to a bad input, any other exception fails the harness, naming its type and message.
template <class... Documented, class Parse>
void documented_errors_only(Parse&& parse) {
  try {
    parse();
  } catch (const std::exception& e) {
    if ((dynamic_cast<const Documented*>(&e) || ...)) return;
    fail("undocumented exception " + type_name(e) + ": " + e.what());
  }
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace cubeswarm::fuzz
