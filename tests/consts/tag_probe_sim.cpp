// What it2sim signs: each stdin line "KEY MESSAGE" (hex; KEY "-" for none,
// as --insecure) is sealed by sim/link.cpp's Signer under that key and
// printed back in hex, its last 12 bytes (tag, crc) rewritten. For
// check_tags.py, which holds the result against Python's hmac.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "link.hpp"

namespace {

std::vector<uint8_t> from_hex(const std::string& s)
{
    std::vector<uint8_t> out;
    for (size_t i = 0; i + 1 < s.size(); i += 2) {
        out.push_back(static_cast<uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
    }
    return out;
}

}  // namespace

int main()
{
    std::string k, m;
    while (std::cin >> k >> m) {
        std::unique_ptr<it2sim::Signer> signer;
        if (k == "-") {
            signer = std::make_unique<it2sim::Signer>(nullptr);
        } else {
            const std::vector<uint8_t> bytes = from_hex(k);
            if (bytes.size() != it2sim::kKeyBytes) {
                return 2;
            }
            it2sim::Key key{};
            std::copy(bytes.begin(), bytes.end(), key.begin());
            signer = std::make_unique<it2sim::Signer>(&key);
        }
        std::vector<uint8_t> msg = from_hex(m);
        signer->seal(msg.data(), msg.size());
        for (uint8_t b : msg) {
            std::printf("%02x", b);
        }
        std::printf("\n");
    }
    return 0;
}
