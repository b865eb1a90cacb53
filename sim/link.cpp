#include "link.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <zlib.h>

namespace it2sim {

const char* const kSensorsChannel = "IT2_SENSORS";
const char* const kMotorsChannel = "IT2_MOTORS";
const char* const kPoseChannel = "IT2_POSE";
const char* const kEpisodeChannel = "IT2_EPISODE";

namespace {

using Clock = std::chrono::steady_clock;

// From the OS (std::random_device reads getrandom/urandom), never from
// --seed: two runs on one bus must not share an id, and no result may
// depend on it.
int64_t random_run_id()
{
    std::random_device rd;
    uint64_t v = 0;
    while (v == 0) {  // 0 means "no run" on the wire
        v = (static_cast<uint64_t>(rd()) << 32) ^ static_cast<uint64_t>(rd());
    }
    return static_cast<int64_t>(v);
}

}  // namespace

uint32_t message_crc(const uint8_t* data, size_t n)
{
    return static_cast<uint32_t>(crc32(0L, data, static_cast<uInt>(n - 4)));
}

bool read_key_file(const std::string& path, Key* key, std::string* err)
{
    const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        *err = path + ": " + std::strerror(errno);
        return false;
    }
    struct stat st {};
    uint8_t buf[kKeyBytes + 1];
    ssize_t n;
    bool ok = false;
    if (fstat(fd, &st) != 0) {
        *err = path + ": " + std::strerror(errno);
    } else if (!S_ISREG(st.st_mode)) {
        *err = path + ": not a regular file";
    } else if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
        // A key others can read authenticates nothing.
        char mode[8];
        std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(st.st_mode & 0777));
        *err = path + ": readable by others (mode " + mode + "): chmod 600 it";
    } else if ((n = read(fd, buf, sizeof buf)) != static_cast<ssize_t>(kKeyBytes)) {
        *err = n < 0 ? path + ": " + std::strerror(errno)
                     : path + ": not a key: " +
                           (n > static_cast<ssize_t>(kKeyBytes)
                                ? "more than " + std::to_string(kKeyBytes)
                                : std::to_string(n)) +
                           " bytes, not " + std::to_string(kKeyBytes);
    } else {
        std::copy(buf, buf + kKeyBytes, key->begin());
        ok = true;
    }
    OPENSSL_cleanse(buf, sizeof buf);
    close(fd);
    return ok;
}

// Keyed once; each message re-initialises the context with the same key
// (EVP_MAC_init with none), a quarter of the cost of a one-shot HMAC().
Signer::Signer(const Key* key)
{
    if (key == nullptr) {
        return;
    }
    char digest[] = "SHA256";
    OSSL_PARAM params[] = {
        OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0),
        OSSL_PARAM_construct_end(),
    };
    mac_ = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
    ctx_ = mac_ != nullptr ? EVP_MAC_CTX_new(mac_) : nullptr;
    if (ctx_ == nullptr || EVP_MAC_init(ctx_, key->data(), key->size(), params) != 1) {
        EVP_MAC_CTX_free(ctx_);
        EVP_MAC_free(mac_);
        throw std::runtime_error("cannot set up HMAC-SHA-256 (OpenSSL)");
    }
}

Signer::~Signer()
{
    EVP_MAC_CTX_free(ctx_);
    EVP_MAC_free(mac_);
}

void Signer::tag(const uint8_t* data, size_t n, uint8_t out[kTagBytes])
{
    uint8_t mac[EVP_MAX_MD_SIZE];
    size_t len = 0;
    if (EVP_MAC_init(ctx_, nullptr, 0, nullptr) != 1 ||
        EVP_MAC_update(ctx_, data, n - kTagBytes - 4) != 1 ||
        EVP_MAC_final(ctx_, mac, &len, sizeof mac) != 1 || len < kTagBytes) {
        throw std::runtime_error("HMAC-SHA-256 failed (OpenSSL)");
    }
    std::copy(mac, mac + kTagBytes, out);
}

void Signer::seal(uint8_t* data, size_t n)
{
    uint8_t* t = data + n - 4 - kTagBytes;
    std::fill(t, t + kTagBytes, uint8_t{0});
    if (ctx_ != nullptr) {
        tag(data, n, t);
    }
    const uint32_t crc = message_crc(data, n);
    for (int i = 0; i < 4; ++i) {
        data[n - 4 + static_cast<size_t>(i)] = static_cast<uint8_t>(crc >> (24 - 8 * i));
    }
}

bool Signer::tag_ok(const uint8_t* data, size_t n)
{
    if (ctx_ == nullptr) {
        return true;
    }
    uint8_t want[kTagBytes];
    tag(data, n, want);
    return CRYPTO_memcmp(want, data + n - 4 - kTagBytes, kTagBytes) == 0;
}

Link::Link(const std::string& url, const Key* key)
    : lcm_(url), signer_(key), run_id_(random_run_id())
{
    if (lcm_.good()) {
        lcm_.subscribe(kMotorsChannel, &Link::on_motors, this);
    }
}

// The tag and the crc are every message's last fields, so they are patched
// into the last 12 bytes of the encoding (the crc big-endian, as LCM writes
// an int32).
template <class Msg>
void Link::publish_sealed(const char* channel, Msg msg)
{
    msg.run_id = run_id_;
    msg.crc = 0;
    const int n = msg.getEncodedSize();
    buf_.resize(static_cast<size_t>(n));
    if (msg.encode(buf_.data(), 0, n) != n) {
        return;
    }
    signer_.seal(buf_.data(), buf_.size());
    if (lcm_.publish(channel, buf_.data(), static_cast<unsigned>(n)) != 0 && !publish_failed_) {
        publish_failed_ = true;
        std::fprintf(stderr, "warning: it2sim: LCM publish failed on %s; will retry\n", channel);
    }
}

void Link::publish(const hal_frame& frame, const it2sim_pose& pose)
{
    it2nav::sensor_frame_t f{};
    f.utime = frame.utime;
    f.seq = frame.seq;
    f.episode = frame.episode;
    f.step = frame.step;
    f.eval = static_cast<int8_t>(frame.eval);
    std::copy(std::begin(frame.ranges_m), std::end(frame.ranges_m), f.ranges_m);
    f.range_max_m = frame.range_max_m;
    f.goal_dist_m = frame.goal_dist_m;
    f.goal_angle_rad = frame.goal_angle_rad;
    f.collision = static_cast<int8_t>(frame.collision);
    f.goal_reached = static_cast<int8_t>(frame.goal_reached);
    f.timeout = static_cast<int8_t>(frame.timeout);
    f.done = static_cast<int8_t>(frame.done);
    f.ctl_id = ctl_id_;
    publish_sealed(kSensorsChannel, f);

    it2nav::robot_pose_t p{};
    p.utime = pose.utime;
    p.seq = pose.seq;
    p.episode = pose.episode;
    p.step = pose.step;
    p.x_m = pose.x_m;
    p.y_m = pose.y_m;
    p.theta_rad = pose.theta_rad;
    p.v_mps = pose.v_mps;
    p.omega_radps = pose.omega_radps;
    publish_sealed(kPoseChannel, p);
}

void Link::publish(const it2sim_event& event)
{
    it2nav::episode_event_t m{};
    m.utime = event.utime;
    m.seq = event.seq;
    m.kind = event.kind;
    m.episode = event.episode;
    m.eval = event.eval;
    m.steps = event.steps;
    m.reward = event.reward;
    m.sim_time_s = event.sim_time_s;
    publish_sealed(kEpisodeChannel, m);
}

bool Link::from_our_controller(const it2nav::motor_command_t& msg)
{
    if (msg.run_id != run_id_) {
        ++drops_.wrong_run;
        return false;
    }
    if (msg.claim) {
        if (ctl_id_ == 0 && msg.ctl_id != 0 && msg.seq == awaited_seq_) {
            ctl_id_ = msg.ctl_id;  // the first claim wins; later frames name it
            paired_now_ = true;
        } else if (msg.ctl_id != ctl_id_) {
            ++drops_.other_controller;  // lost the race for this run
        }
        return false;  // a claim is never an answer
    }
    if (ctl_id_ == 0 || msg.ctl_id != ctl_id_) {
        ++drops_.other_controller;
        return false;
    }
    return true;
}

void Link::on_motors(const lcm::ReceiveBuffer* rbuf, const std::string&)
{
    static const int kSize = it2nav::motor_command_t{}.getEncodedSize();
    it2nav::motor_command_t msg{};
    const int n = static_cast<int>(rbuf->data_size);
    // Exactly the type's size: a padded copy is no command either.
    if (n != kSize || msg.decode(rbuf->data, 0, n) != n) {
        ++drops_.undecodable;
        if (refusals_.undecodable++ == 0) {
            std::fprintf(stderr,
                         "warning: it2sim: dropped a %u-byte message on %s that is no "
                         "motor_command_t (reported once, counted)\n",
                         rbuf->data_size, kMotorsChannel);
        }
        return;
    }
    if (message_crc(static_cast<const uint8_t*>(rbuf->data), rbuf->data_size) !=
        static_cast<uint32_t>(msg.crc)) {
        ++drops_.bad_crc;
        return;
    }
    // Before pairing: an unsigned claim takes no run.
    if (!signer_.tag_ok(static_cast<const uint8_t*>(rbuf->data), rbuf->data_size)) {
        ++drops_.bad_tag;
        return;
    }
    if (!from_our_controller(msg)) {
        return;
    }
    if (msg.seq > awaited_seq_) {
        ++drops_.unexpected_seq;  // the controller never answers a frame not yet sent
        return;
    }
    if (msg.seq != awaited_seq_ || answered_) {
        return;  // a stop (seq -1), an answer to an earlier frame, or a repeat
    }
    answered_ = true;
    answer_ = check_command(msg.left_mps, msg.right_mps, msg.reward, msg.seq, &refusals_);
}

bool Link::exchange(const hal_frame& frame, const it2sim_pose& pose, double resend_s,
                    double timeout_s, Command* out)
{
    awaited_seq_ = frame.seq;
    answered_ = false;
    const auto start = Clock::now();
    const auto give_up =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    const auto every =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(resend_s));
    auto next_send = start;
    while (!answered_) {
        const auto now = Clock::now();
        if (now >= give_up) {
            return false;
        }
        if (paired_now_) {
            // The frame that called for a controller goes out again at once,
            // now naming the one that claimed it: that one acts on it.
            paired_now_ = false;
            publish(frame, pose);
            next_send = now + every;
        } else if (now >= next_send) {
            if (next_send != start) {
                ++resends_;
            }
            publish(frame, pose);
            next_send += every;
        }
        const auto until = std::min(next_send, give_up);
        const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
        // Rounded up, so the loop sleeps rather than spins near a deadline.
        lcm_.handleTimeout(static_cast<int>(std::max<long long>(1, wait.count() + 1)));
    }
    *out = answer_;
    return true;
}

}  // namespace it2sim
