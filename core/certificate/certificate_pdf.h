// certificate.pdf: certificate.html printed by headless Chromium
// (--print-to-pdf), when Chromium is installed.
#ifndef INCAL_CERTIFICATE_CERTIFICATE_PDF_H_
#define INCAL_CERTIFICATE_CERTIFICATE_PDF_H_

#include <optional>
#include <string>

namespace incal {

// The Chromium to print with: $INCAL_CHROMIUM when set (empty: none), else
// /usr/bin/chromium or /usr/bin/chromium-browser; empty when there is none.
std::string FindChromium();

// The PDF of `html`, or empty when there is no Chromium. OutputError when
// Chromium fails or takes more than two minutes (it is then killed).
std::optional<std::string> PrintToPdf(const std::string& html);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_CERTIFICATE_PDF_H_
