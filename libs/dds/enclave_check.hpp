#pragma once
// Checks an enclave's files the way Fast DDS will use them, before it does: Fast DDS only says
// that a participant could not be created, this names the file and what is wrong with it.
#include "dds/security.hpp"

namespace eco::dds {

// Throws DdsError naming the file when a certificate or key does not parse, the certificate is
// not signed by the identity CA or is out of its validity, the key is not the certificate's,
// the governance or permissions are not signed by the permissions CA, or the permissions grant
// another subject than the certificate's.
void check_enclave(const EnclaveFiles& files);

}  // namespace eco::dds
