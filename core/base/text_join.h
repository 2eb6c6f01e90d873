// Texts joined with a separator between them (lists in messages and cells).
#ifndef INCAL_TEXT_JOIN_H_
#define INCAL_TEXT_JOIN_H_

#include <string>
#include <vector>

namespace incal {

std::string Join(const std::vector<std::string>& parts, const std::string& separator);

}  // namespace incal

#endif  // INCAL_TEXT_JOIN_H_
