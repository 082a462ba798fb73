// Tabor DEM — checkpoint binary I/O primitives.
//
// File layout (all integers little-endian uint64 unless noted; the build refuses big-endian):
//   magic        8 bytes  "TABORCKP"
//   format_len   u64, then format_len bytes of the format name (at most 256)
//   version      u64
//   payload_len  u64
//   payload      payload_len bytes (what BinaryWriter accumulated)
//   checksum     u64 FNV-1a 64 over every byte from format_len to the end of the payload
//                (header fields after the magic, and the payload)
// Inside the payload: double / uint64 / int64 as their 8 raw bytes; a string as u64 length +
// bytes; a vector as u64 count + u64 sizeof(T) + count * sizeof(T) raw bytes; a section as
// u32 marker "SECT" + tag (string) + u64 body length + body.
//
// FNV-1a 64 changes on any single changed byte (each step is a bijection of the state), and the
// length field catches truncation; it is not a cryptographic hash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace tabor {

/// Any refusal to read a checkpoint; the message starts with "checkpoint <path>: ".
class CheckpointError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// FNV-1a 64-bit hash: h = 0xcbf29ce484222325; for each byte h = (h ^ byte) * 0x100000001b3
/// (Fowler, Noll, Vo; http://www.isthe.com/chongo/tech/comp/fnv/).
std::uint64_t fnv1a64(std::span<const std::byte> bytes,
                      std::uint64_t h = 0xcbf29ce484222325ULL);

/// Element types write_vector / read_vector accept: trivially copyable, not bool.
template <class T>
concept CheckpointPod = std::is_trivially_copyable_v<T> && !std::is_same_v<T, bool>;

/// Accumulates a checkpoint payload in memory, then saves it atomically.
class BinaryWriter {
public:
    /// The 8 raw bytes of v (NaN payloads and -0.0 preserved).
    void write(double v);
    /// The 8 bytes of v, little-endian.
    void write(std::uint64_t v);
    /// The 8 bytes of v, two's complement little-endian.
    void write(std::int64_t v);
    /// u64 length, then the bytes (no terminator).
    void write(const std::string& s);

    /// u64 element count, u64 sizeof(T), then the raw bytes of the elements.
    template <CheckpointPod T>
    void write_vector(const std::vector<T>& v) {
        write(static_cast<std::uint64_t>(v.size()));
        write(static_cast<std::uint64_t>(sizeof(T)));
        append(v.data(), v.size() * sizeof(T));
    }

    /// Opens a tagged section: u32 "SECT", tag, u64 body length (patched by end_section).
    /// Sections nest.
    void begin_section(std::string tag);
    /// Closes the innermost open section. Throws std::logic_error if none is open.
    void end_section();

    /// The payload so far.
    std::span<const std::byte> bytes() const { return buf_; }
    std::size_t size() const { return buf_.size(); }

    /// Writes the file (layout above) atomically: to "<path>.tmp.<pid>", fsync, rename over
    /// path, fsync the directory. A killed run leaves either the old file or the new one.
    /// Throws std::logic_error if a section is still open, std::runtime_error on I/O failure.
    void save(const std::filesystem::path& path, std::string_view format_name, std::uint64_t version) const;

    /// The complete file image save() would write (for tests and in-memory transport).
    std::vector<std::byte> file_image(std::string_view format_name, std::uint64_t version) const;

private:
    void append(const void* p, std::size_t n);
    std::vector<std::byte> buf_;
    std::vector<std::size_t> open_;  // offsets of the length fields of open sections
};

/// Reads a checkpoint written by BinaryWriter. All checks throw CheckpointError.
class BinaryReader {
public:
    /// The largest checkpoint file load() reads (16 GiB); larger files are refused before reading.
    static constexpr std::uint64_t kMaxFileBytes = std::uint64_t{16} << 30;
    /// Reads path (a regular file of at most kMaxFileBytes; a device, FIFO or directory is
    /// refused before anything is read) and verifies, in this order: magic ("...: not a Tabor checkpoint"), format
    /// name ("...: format 'x', expected 'y'"), version ("...: version 3, this build reads
    /// version 1"), length ("...: file truncated ..."), checksum ("...: checksum mismatch (file
    /// corrupt or truncated)"). Format and version are checked before the checksum so a file
    /// from another build is named as such even if later versions change the checksum.
    static BinaryReader load(const std::filesystem::path& path, std::string_view expected_format,
                             std::uint64_t expected_version);

    /// Same checks on an in-memory file image; `name` stands for the path in messages.
    static BinaryReader from_image(std::vector<std::byte> image, std::string name, std::string_view expected_format,
                                   std::uint64_t expected_version);

    /// Next value: T is double, std::uint64_t, std::int64_t, std::string, or another
    /// CheckpointPod (raw sizeof(T) bytes). Throws if it would read past the innermost section
    /// or the payload.
    template <class T>
    T read() {
        if constexpr (std::is_same_v<T, std::string>) {
            return read_string();
        } else {
            static_assert(CheckpointPod<T>, "read<T>: T must be std::string or trivially copyable (not bool)");
            T v;
            std::memcpy(&v, take(sizeof(T), "value"), sizeof(T));
            return v;
        }
    }

    /// u64 count, u64 element size (must equal sizeof(T)), then the elements.
    template <CheckpointPod T>
    std::vector<T> read_vector() {
        const auto n = read<std::uint64_t>();
        const auto elem = read<std::uint64_t>();
        if (elem != sizeof(T))
            fail("vector element size " + std::to_string(elem) + " found, " + std::to_string(sizeof(T)) +
                 " expected");
        if (n > remaining() / sizeof(T))
            fail("vector of " + std::to_string(n) + " elements runs past the end of " + where());
        std::vector<T> v(static_cast<std::size_t>(n));
        if (n > 0) std::memcpy(v.data(), take(v.size() * sizeof(T), "vector"), v.size() * sizeof(T));
        return v;
    }

    /// Enters a section written by begin_section(tag). Throws "...: section 'particles'
    /// expected, found 'geometry'" (or "found no section" when no marker is there).
    void expect_section(std::string_view tag);
    /// Leaves the innermost section; throws if part of its body was not read.
    void end_section();

    /// Bytes left in the innermost open section (or the payload): a bound on any count read next.
    std::size_t remaining() const { return limit() - pos_; }
    /// True when the whole payload has been read (and no section is open).
    bool at_end() const { return pos_ == payload_end_ && sections_.empty(); }

    const std::string& name() const { return name_; }
    const std::string& format() const { return format_; }
    std::uint64_t version() const { return version_; }

private:
    struct Open {
        std::string tag;
        std::size_t end;
    };
    BinaryReader() = default;
    [[noreturn]] void fail(const std::string& what) const;
    std::string read_string();
    const std::byte* take(std::size_t n, const char* what);
    std::size_t limit() const { return sections_.empty() ? payload_end_ : sections_.back().end; }
    std::string where() const;

    std::vector<std::byte> data_;
    std::string name_, format_;
    std::uint64_t version_ = 0;
    std::size_t pos_ = 0, payload_end_ = 0;
    std::vector<Open> sections_;
};

}  // namespace tabor
