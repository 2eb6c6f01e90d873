// "Did you mean ...?": the closest of a list of names to a misspelt one, for
// error messages about config keys, plugin names and coefficient names.
#ifndef INCAL_TEXT_MATCH_H_
#define INCAL_TEXT_MATCH_H_

#include <string>
#include <vector>

namespace incal {

// The closest candidate within a small edit distance (a third of the word's
// length, at least 2), or "".
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

// "; did you mean 'x'?" for the closest candidate, or "".
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace incal

#endif  // INCAL_TEXT_MATCH_H_
