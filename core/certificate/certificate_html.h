// certificate.html: the certificate as one printable page (A4 or Letter):
// the verdict first, the term table, the survey uncertainty beside the tool
// code's, the field-QC bands, the validation angles and the coefficients
// (docs/certificate.md, "certificate.html").
#ifndef INCAL_CERTIFICATE_CERTIFICATE_HTML_H_
#define INCAL_CERTIFICATE_CERTIFICATE_HTML_H_

#include <string>

#include "certificate/certificate.h"

namespace incal {

std::string CertificateHtml(const Certificate& certificate, const FitResult& result);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_CERTIFICATE_HTML_H_
