#pragma once
// SHA-256 (FIPS 180-4) for content hashes: certificates name the scenario file and the bound
// certificates they rely on by hash. Own implementation, checked against the FIPS test vectors.
// O(length).

#include <string>
#include <string_view>

namespace twtlkit::verify {

/// Lower-case hex SHA-256 digest (64 characters) of `data`.
[[nodiscard]] std::string sha256_hex(std::string_view data);

}  // namespace twtlkit::verify
