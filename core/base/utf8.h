// UTF-8 validity, so that every JSON output is valid whatever the input.
#ifndef INCAL_UTF8_H_
#define INCAL_UTF8_H_

#include <string>
#include <string_view>

namespace incal {

// Offset of the first byte that does not start a well-formed UTF-8
// sequence (overlong forms, surrogates and values past U+10FFFF count as
// malformed), or std::string::npos when the text is valid.
size_t InvalidUtf8Offset(std::string_view text);

// The text with each malformed sequence replaced by U+FFFD.
std::string ToValidUtf8(const std::string& text);

}  // namespace incal

#endif  // INCAL_UTF8_H_
