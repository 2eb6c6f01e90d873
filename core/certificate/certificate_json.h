// The certificate's files: certificate.json holds every figure
// (docs/formats.md, "certificate.json").
#ifndef INCAL_CERTIFICATE_CERTIFICATE_JSON_H_
#define INCAL_CERTIFICATE_CERTIFICATE_JSON_H_

#include <string>
#include <vector>

#include "certificate/certificate.h"
#include "io/output_set.h"

namespace incal {

std::string CertificateJson(const Certificate& certificate, const FitResult& result);
// The certificate's files for the fit's output set (outputs/fit_outputs.h
// owns their names): certificate.json, certificate.html, and
// certificate.pdf when Chromium is installed (certificate_pdf.h).
std::vector<OutputFile> CertificateFiles(const Certificate& certificate, const FitResult& result);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_CERTIFICATE_JSON_H_
