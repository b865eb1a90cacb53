// The lockstep link to the controller over LCM: publish a frame, wait for
// the motor command that answers its seq, republish while none comes.
//
// The bus may be shared, so every message carries the run's id and a
// CRC-32 (hal/lcmtypes/sensor_frame_t.lcm defines both), and a run drives
// one controller: the first that claims it (docs/simulator.md, "Run id,
// controller id, CRC"). Commands of other runs or controllers, corrupt
// ones, and ones ahead of the awaited seq are dropped and counted.
//
// Those checks stop accidents, not a forger who copies ids and computes a
// CRC: with the run's key (--key-file) every message also carries a tag,
// HMAC-SHA-256 truncated to 8 bytes (OpenSSL's), and a command without the
// key's tag is dropped before any other rule sees it, a claim included.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <openssl/types.h>

#include <lcm/lcm-cpp.hpp>

#include <it2nav/episode_event_t.hpp>
#include <it2nav/motor_command_t.hpp>
#include <it2nav/robot_pose_t.hpp>
#include <it2nav/sensor_frame_t.hpp>

#include "command.hpp"
#include "include/it2sim.h"
#include "record.hpp"

namespace it2sim {

extern const char* const kSensorsChannel;  // IT2_SENSORS
extern const char* const kMotorsChannel;   // IT2_MOTORS
extern const char* const kPoseChannel;     // IT2_POSE
extern const char* const kEpisodeChannel;  // IT2_EPISODE

// CRC-32 of the n - 4 bytes before a message's last field, its crc
// (zlib's crc32, the firmware's it2_crc32).
uint32_t message_crc(const uint8_t* data, size_t n);

// The run's key: 32 bytes, the tag's HMAC-SHA-256 key.
constexpr size_t kKeyBytes = 32;
constexpr size_t kTagBytes = 8;
using Key = std::array<uint8_t, kKeyBytes>;

// The key in the file at path: false, with one line in *err, when it
// cannot be read, group or others may read or write it, or it is not
// exactly kKeyBytes long. Unlinks nothing (the file is the caller's).
bool read_key_file(const std::string& path, Key* key, std::string* err);

// The tag and crc of every message (hal/lcmtypes/sensor_frame_t.lcm): the
// first kTagBytes of HMAC-SHA-256(key, data[0 : n - 12]) in
// data[n - 12 : n - 4], then the CRC-32 of data[0 : n - 4]. Without a key
// (--insecure) tags are all 0 and none is checked.
class Signer {
public:
    explicit Signer(const Key* key);  // nullptr: no key
    ~Signer();
    Signer(const Signer&) = delete;
    Signer& operator=(const Signer&) = delete;

    bool keyed() const { return ctx_ != nullptr; }
    // Writes the tag and crc into the last 12 bytes of the n-byte data.
    void seal(uint8_t* data, size_t n);
    // true when the n-byte data carries the key's tag (always without a key).
    bool tag_ok(const uint8_t* data, size_t n);

private:
    void tag(const uint8_t* data, size_t n, uint8_t out[kTagBytes]);
    EVP_MAC* mac_ = nullptr;
    EVP_MAC_CTX* ctx_ = nullptr;
};

class Link {
public:
    // url: an LCM provider URL, "" for LCM's default; key: the run's, or
    // nullptr (--insecure). Draws the run id.
    Link(const std::string& url, const Key* key);
    Link(const Link&) = delete;
    Link& operator=(const Link&) = delete;

    bool good() { return lcm_.good(); }

    // Each as its LCM message, stamped with the run id (the frame also
    // with the paired controller's id) and the crc, then published.
    void publish(const hal_frame& frame, const it2sim_pose& pose);
    void publish(const it2sim_event& event);

    // Publishes frame and pose, then waits for the command with frame.seq,
    // republishing both unchanged every resend_s of wall time (at once when
    // a controller's claim pairs the run). Returns false when none came
    // within timeout_s.
    bool exchange(const hal_frame& frame, const it2sim_pose& pose, double resend_s,
                  double timeout_s, Command* out);

    const Refusals& refusals() const { return refusals_; }
    const Drops& drops() const { return drops_; }
    long resends() const { return resends_; }
    int64_t run_id() const { return run_id_; }
    int64_t controller_id() const { return ctl_id_; }

private:
    void on_motors(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    // true when msg (whole, crc checked) is of this run and from its
    // controller; pairs the run with the first claim for the awaited frame.
    bool from_our_controller(const it2nav::motor_command_t& msg);
    template <class Msg>
    void publish_sealed(const char* channel, Msg msg);

    lcm::LCM lcm_;
    Signer signer_;
    int64_t run_id_ = 0;
    int64_t ctl_id_ = 0;  // the controller the run is paired with, 0 until a claim
    bool paired_now_ = false;
    int32_t awaited_seq_ = -1;
    bool answered_ = false;
    Command answer_;
    Refusals refusals_;
    Drops drops_;
    long resends_ = 0;
    bool publish_failed_ = false;
    std::vector<uint8_t> buf_;
};

}  // namespace it2sim
