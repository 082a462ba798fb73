// Tabor DEM — checkpoint binary I/O primitives. Layout and checks: see binary_io.hpp.
#include "tabor/core/binary_io.hpp"

#include <bit>
#include <cerrno>
#include <fstream>
#include <iterator>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tabor {

static_assert(std::endian::native == std::endian::little,
              "Tabor checkpoints are little-endian raw images; a big-endian build needs byte swapping");

namespace {

constexpr char kMagic[8] = {'T', 'A', 'B', 'O', 'R', 'C', 'K', 'P'};
constexpr std::uint32_t kSectionMarker = 0x54434553u;  // "SECT" in little-endian byte order
constexpr std::uint64_t kMaxFormatName = 256;

/// Append raw bytes (resize + memcpy: vector::insert from a pointer range trips a GCC 12
/// -Wstringop-overflow false positive here).
void put_bytes(std::vector<std::byte>& out, const void* p, std::size_t n) {
    const std::size_t at = out.size();
    out.resize(at + n);
    if (n) std::memcpy(out.data() + at, p, n);
}

void put_u64(std::vector<std::byte>& out, std::uint64_t v) { put_bytes(out, &v, sizeof v); }

std::uint64_t get_u64(const std::byte* p) {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

std::string errno_text() { return std::strerror(errno); }

/// Writes all of data to fd; throws std::runtime_error naming path on failure.
void write_all(int fd, const std::byte* data, std::size_t n, const std::string& path) {
    while (n > 0) {
        const ssize_t w = ::write(fd, data, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error("checkpoint " + path + ": write failed: " + errno_text());
        }
        data += w;
        n -= static_cast<std::size_t>(w);
    }
}

/// Atomic durable replace: write "<path>.tmp.<pid>", fsync it, rename over path, fsync the
/// directory (POSIX rename is atomic within a file system).
void atomic_write_durable(const std::filesystem::path& path, const std::vector<std::byte>& image) {
    const std::string final_name = path.string();
    const std::string tmp = final_name + ".tmp." + std::to_string(::getpid());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("checkpoint " + final_name + ": cannot create " + tmp + ": " + errno_text());
    try {
        write_all(fd, image.data(), image.size(), final_name);
        if (::fsync(fd) != 0) throw std::runtime_error("checkpoint " + final_name + ": fsync failed: " + errno_text());
    } catch (...) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw;
    }
    if (::close(fd) != 0) {
        ::unlink(tmp.c_str());
        throw std::runtime_error("checkpoint " + final_name + ": close failed: " + errno_text());
    }
    if (::rename(tmp.c_str(), final_name.c_str()) != 0) {
        const std::string e = errno_text();
        ::unlink(tmp.c_str());
        throw std::runtime_error("checkpoint " + final_name + ": rename from " + tmp + " failed: " + e);
    }
    // Make the rename itself durable. Failure here is not fatal: the file is complete.
    std::filesystem::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

}  // namespace

std::uint64_t fnv1a64(std::span<const std::byte> bytes, std::uint64_t h) {
    for (std::byte b : bytes) {
        h ^= static_cast<std::uint64_t>(b);
        h *= 0x100000001b3ULL;
    }
    return h;
}

// ---------------------------------------------------------------------------------------------
// BinaryWriter

void BinaryWriter::append(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(p);
    buf_.insert(buf_.end(), b, b + n);
}

void BinaryWriter::write(double v) { append(&v, sizeof v); }
void BinaryWriter::write(std::uint64_t v) { append(&v, sizeof v); }
void BinaryWriter::write(std::int64_t v) { append(&v, sizeof v); }
void BinaryWriter::write(const std::string& s) {
    write(static_cast<std::uint64_t>(s.size()));
    append(s.data(), s.size());
}

void BinaryWriter::begin_section(std::string tag) {
    append(&kSectionMarker, sizeof kSectionMarker);
    write(tag);
    open_.push_back(buf_.size());
    write(std::uint64_t{0});  // body length, patched by end_section
}

void BinaryWriter::end_section() {
    if (open_.empty()) throw std::logic_error("BinaryWriter::end_section: no open section");
    const std::size_t at = open_.back();
    open_.pop_back();
    const std::uint64_t len = buf_.size() - (at + sizeof(std::uint64_t));
    std::memcpy(buf_.data() + at, &len, sizeof len);
}

std::vector<std::byte> BinaryWriter::file_image(std::string_view format_name, std::uint64_t version) const {
    if (!open_.empty())
        throw std::logic_error("BinaryWriter: " + std::to_string(open_.size()) + " section(s) still open at save");
    if (format_name.size() > kMaxFormatName)
        throw std::invalid_argument("BinaryWriter: format name longer than 256 bytes");
    std::vector<std::byte> out;
    out.reserve(buf_.size() + 64 + format_name.size());
    put_bytes(out, kMagic, sizeof kMagic);
    put_u64(out, format_name.size());
    put_bytes(out, format_name.data(), format_name.size());
    put_u64(out, version);
    put_u64(out, buf_.size());
    put_bytes(out, buf_.data(), buf_.size());
    const std::uint64_t h = fnv1a64(std::span<const std::byte>(out).subspan(sizeof kMagic));
    put_u64(out, h);
    return out;
}

void BinaryWriter::save(const std::filesystem::path& path, std::string_view format_name,
                        std::uint64_t version) const {
    atomic_write_durable(path, file_image(format_name, version));
}

// ---------------------------------------------------------------------------------------------
// BinaryReader

void BinaryReader::fail(const std::string& what) const { throw CheckpointError("checkpoint " + name_ + ": " + what); }

std::string BinaryReader::where() const {
    return sections_.empty() ? std::string("the payload") : "section '" + sections_.back().tag + "'";
}

const std::byte* BinaryReader::take(std::size_t n, const char* what) {
    if (n > remaining())
        fail(std::string("reading a ") + what + " of " + std::to_string(n) + " bytes runs past the end of " + where() +
             " (" + std::to_string(remaining()) + " bytes left)");
    const std::byte* p = data_.data() + pos_;
    pos_ += n;
    return p;
}

std::string BinaryReader::read_string() {
    const auto n = read<std::uint64_t>();
    if (n > remaining()) fail("string of " + std::to_string(n) + " bytes runs past the end of " + where());
    const auto* p = reinterpret_cast<const char*>(take(static_cast<std::size_t>(n), "string"));
    return std::string(p, static_cast<std::size_t>(n));
}

BinaryReader BinaryReader::load(const std::filesystem::path& path, std::string_view expected_format,
                                std::uint64_t expected_version) {
    // a device (/dev/zero), FIFO or directory would be read without end: only regular files, and
    // only as many bytes as the file had when it was opened
    const std::string name = path.string();
    const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw CheckpointError("checkpoint " + name + ": cannot open for reading: " + errno_text());
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw CheckpointError("checkpoint " + name + ": not a regular file");
    }
    if (static_cast<std::uint64_t>(st.st_size) > kMaxFileBytes) {
        ::close(fd);
        throw CheckpointError("checkpoint " + name + ": " + std::to_string(st.st_size) + " bytes, more than a checkpoint may have (" +
                              std::to_string(kMaxFileBytes) + ")");
    }
    std::vector<std::byte> image(static_cast<std::size_t>(st.st_size));
    std::size_t got = 0;
    while (got < image.size()) {
        const ssize_t n = ::read(fd, image.data() + got, image.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const std::string e = errno_text();
            ::close(fd);
            throw CheckpointError("checkpoint " + name + ": read error: " + e);
        }
        if (n == 0) break;
        got += static_cast<std::size_t>(n);
    }
    ::close(fd);
    image.resize(got);
    return from_image(std::move(image), name, expected_format, expected_version);
}

BinaryReader BinaryReader::from_image(std::vector<std::byte> image, std::string name,
                                      std::string_view expected_format, std::uint64_t expected_version) {
    BinaryReader r;
    r.data_ = std::move(image);
    r.name_ = std::move(name);
    const std::size_t size = r.data_.size();
    const std::byte* d = r.data_.data();
    if (size < sizeof kMagic || std::memcmp(d, kMagic, sizeof kMagic) != 0)
        r.fail("not a Tabor checkpoint (no TABORCKP magic)");
    std::size_t pos = sizeof kMagic;
    auto need = [&](std::size_t n, const char* what) {
        if (size - pos < n)
            r.fail(std::string("file truncated in the header (") + what + "; " + std::to_string(size) + " bytes)");
    };
    need(8, "format name length");
    const std::uint64_t flen = get_u64(d + pos);
    pos += 8;
    if (flen > kMaxFormatName) r.fail("corrupt header (format name length " + std::to_string(flen) + ")");
    need(static_cast<std::size_t>(flen), "format name");
    r.format_.assign(reinterpret_cast<const char*>(d + pos), static_cast<std::size_t>(flen));
    pos += static_cast<std::size_t>(flen);
    if (r.format_ != expected_format)
        r.fail("format '" + r.format_ + "', this build expects '" + std::string(expected_format) + "'");
    need(8, "version");
    r.version_ = get_u64(d + pos);
    pos += 8;
    if (r.version_ != expected_version)
        r.fail("version " + std::to_string(r.version_) + ", this build reads version " +
               std::to_string(expected_version));
    need(8, "payload length");
    const std::uint64_t plen = get_u64(d + pos);
    pos += 8;
    const std::size_t avail = size - pos;
    if (avail < 8 || plen > avail - 8)
        r.fail("checksum mismatch (file corrupt or truncated): file truncated, header announces " +
               std::to_string(plen) + " payload bytes + 8 checksum bytes, " + std::to_string(avail) + " present");
    if (plen != avail - 8)
        r.fail("corrupt: " + std::to_string(avail - 8 - plen) + " unexpected bytes after the checksum");
    const std::size_t payload_begin = pos;
    const std::size_t payload_end = pos + static_cast<std::size_t>(plen);
    const std::uint64_t stored = get_u64(d + payload_end);
    const std::uint64_t computed =
        fnv1a64(std::span<const std::byte>(d + sizeof kMagic, payload_end - sizeof kMagic));
    if (stored != computed) r.fail("checksum mismatch (file corrupt or truncated)");
    r.pos_ = payload_begin;
    r.payload_end_ = payload_end;
    return r;
}

void BinaryReader::expect_section(std::string_view tag) {
    std::uint32_t marker = 0;
    if (remaining() >= sizeof marker) std::memcpy(&marker, data_.data() + pos_, sizeof marker);
    if (remaining() < sizeof marker || marker != kSectionMarker)
        fail("section '" + std::string(tag) + "' expected, found no section marker in " + where());
    pos_ += sizeof marker;
    const std::string found = read_string();
    if (found != tag) fail("section '" + std::string(tag) + "' expected, found '" + found + "'");
    const auto len = read<std::uint64_t>();
    if (len > remaining()) fail("section '" + found + "' of " + std::to_string(len) + " bytes runs past the end of " + where());
    sections_.push_back({found, pos_ + static_cast<std::size_t>(len)});
}

void BinaryReader::end_section() {
    if (sections_.empty()) fail("end_section() with no open section");
    const Open& s = sections_.back();
    if (pos_ != s.end)
        fail("section '" + s.tag + "': " + std::to_string(s.end - pos_) + " bytes left unread (reader and writer disagree)");
    sections_.pop_back();
}

}  // namespace tabor
