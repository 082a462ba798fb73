// Tests of the checkpoint primitives: bitwise round trips, and refusal (with the right message)
// of truncated, corrupted, wrong-version, wrong-magic, wrong-format and wrong-section files.
#include "tabor/core/binary_io.hpp"
#include "tabor/core/vec3.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

using namespace tabor;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
    const fs::path d = fs::temp_directory_path() / ("tabor_test_binary_io_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

std::vector<char> slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::vector<char>& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <class F>
std::string checkpoint_error(F&& f) {
    try {
        f();
    } catch (const CheckpointError& e) {
        return e.what();
    }
    return "(no CheckpointError)";
}

/// A small but structured checkpoint.
BinaryWriter sample_writer() {
    BinaryWriter w;
    w.begin_section("header");
    w.write(std::string("uniaxial"));
    w.write(std::uint64_t{12345});
    w.end_section();
    w.begin_section("particles");
    w.write_vector(std::vector<Vec3>{{1, 2, 3}, {-0.0, 1e-300, 4}});
    w.write_vector(std::vector<double>{0.5, 0.25});
    w.end_section();
    return w;
}

class BinaryIo : public ::testing::Test {
protected:
    void SetUp() override { dir_ = temp_dir(); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

}  // namespace

TEST(Fnv1a64, KnownVectors) {
    auto h = [](std::string_view s) {
        return fnv1a64(std::span<const std::byte>(reinterpret_cast<const std::byte*>(s.data()), s.size()));
    };
    EXPECT_EQ(h(""), 0xcbf29ce484222325ULL);
    EXPECT_EQ(h("a"), 0xaf63dc4c8601ec8cULL);
    EXPECT_EQ(h("foobar"), 0x85944171f73967e8ULL);
}

TEST_F(BinaryIo, RoundTripBitwise) {
    const double qnan_payload = std::bit_cast<double>(0x7ff8'0000'dead'beefULL);
    const double snan_payload = std::bit_cast<double>(0x7ff0'0000'0000'0001ULL);
    const std::vector<double> doubles = {0.0,
                                         -0.0,
                                         1.0 / 3.0,
                                         std::numeric_limits<double>::denorm_min(),
                                         std::numeric_limits<double>::infinity(),
                                         -std::numeric_limits<double>::infinity(),
                                         qnan_payload,
                                         snan_payload,
                                         std::bit_cast<double>(0xfff8'0000'0000'1234ULL)};
    const std::vector<Vec3> vecs = {{1.5, -2.5, 3.25}, {-0.0, qnan_payload, 1e308}, {}};
    const std::string text = std::string("with\0nul and \xff bytes", 21);

    BinaryWriter w;
    for (double d : doubles) w.write(d);
    w.write(std::numeric_limits<std::uint64_t>::max());
    w.write(std::uint64_t{0});
    w.write(std::numeric_limits<std::int64_t>::min());
    w.write(std::int64_t{-1});
    w.write(text);
    w.write(std::string());
    w.begin_section("particles");
    w.write_vector(vecs);
    w.write_vector(std::vector<std::uint64_t>{});
    w.begin_section("nested");
    w.write_vector(std::vector<std::int32_t>{-7, 7});
    w.end_section();
    w.end_section();
    const fs::path p = dir_ / "rt.ckp";
    w.save(p, "tabor-test", 1);
    EXPECT_FALSE(fs::exists(p.string() + ".tmp." + std::to_string(::getpid())));

    BinaryReader r = BinaryReader::load(p, "tabor-test", 1);
    EXPECT_EQ(r.format(), "tabor-test");
    EXPECT_EQ(r.version(), 1u);
    for (double d : doubles) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(r.read<double>()), std::bit_cast<std::uint64_t>(d));
    }
    EXPECT_EQ(r.read<std::uint64_t>(), std::numeric_limits<std::uint64_t>::max());
    EXPECT_EQ(r.read<std::uint64_t>(), 0u);
    EXPECT_EQ(r.read<std::int64_t>(), std::numeric_limits<std::int64_t>::min());
    EXPECT_EQ(r.read<std::int64_t>(), -1);
    EXPECT_EQ(r.read<std::string>(), text);
    EXPECT_EQ(r.read<std::string>(), "");
    r.expect_section("particles");
    const auto back = r.read_vector<Vec3>();
    ASSERT_EQ(back.size(), vecs.size());
    EXPECT_EQ(std::memcmp(back.data(), vecs.data(), vecs.size() * sizeof(Vec3)), 0);
    EXPECT_TRUE(r.read_vector<std::uint64_t>().empty());
    r.expect_section("nested");
    EXPECT_EQ(r.read_vector<std::int32_t>(), (std::vector<std::int32_t>{-7, 7}));
    EXPECT_FALSE(r.at_end());
    r.end_section();
    r.end_section();
    EXPECT_TRUE(r.at_end());
}

TEST_F(BinaryIo, TruncationRefused) {
    const fs::path p = dir_ / "t.ckp";
    sample_writer().save(p, "tabor-test", 1);
    const auto full = slurp(p);
    // Cut anywhere after the header fields: the length check refuses it.
    for (std::size_t cut : {full.size() - 1, full.size() - 8, full.size() / 2 + 10}) {
        spit(p, std::vector<char>(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut)));
        const std::string msg = checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); });
        EXPECT_NE(msg.find("checkpoint " + p.string() + ": checksum mismatch (file corrupt or truncated)"),
                  std::string::npos)
            << msg;
    }
    // Cut inside the header.
    spit(p, std::vector<char>(full.begin(), full.begin() + 12));
    EXPECT_NE(checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); }).find("truncated"), std::string::npos);
    // Empty file.
    spit(p, {});
    EXPECT_NE(checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); }).find("not a Tabor checkpoint"),
              std::string::npos);
}

TEST_F(BinaryIo, EveryFlippedPayloadByteRefused) {
    const fs::path p = dir_ / "f.ckp";
    sample_writer().save(p, "tabor-test", 1);
    const auto full = slurp(p);
    // Header: 8 magic + 8 + 10 ("tabor-test") + 8 version; payload length field follows.
    const std::size_t after_version = 8 + 8 + 10 + 8;
    for (std::size_t i = after_version; i < full.size(); ++i) {
        auto bad = full;
        bad[i] = static_cast<char>(bad[i] ^ 0x10);
        spit(p, bad);
        const std::string msg = checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); });
        EXPECT_NE(msg.find("checkpoint " + p.string() + ": "), std::string::npos) << "byte " << i;
        if (i >= after_version + 8) {  // payload or checksum byte
            EXPECT_EQ(msg, "checkpoint " + p.string() + ": checksum mismatch (file corrupt or truncated)")
                << "byte " << i;
        }
    }
}

TEST_F(BinaryIo, WrongVersionRefused) {
    const fs::path p = dir_ / "v.ckp";
    sample_writer().save(p, "tabor-test", 3);
    EXPECT_EQ(checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); }),
              "checkpoint " + p.string() + ": version 3, this build reads version 1");
}

TEST_F(BinaryIo, WrongMagicAndFormatRefused) {
    const fs::path p = dir_ / "m.ckp";
    sample_writer().save(p, "tabor-test", 1);
    auto bytes = slurp(p);
    bytes[0] = 'X';
    spit(p, bytes);
    EXPECT_EQ(checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); }),
              "checkpoint " + p.string() + ": not a Tabor checkpoint (no TABORCKP magic)");
    spit(p, {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'});
    EXPECT_NE(checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); }).find("not a Tabor checkpoint"),
              std::string::npos);

    sample_writer().save(p, "tabor-heap", 1);
    EXPECT_EQ(checkpoint_error([&] { BinaryReader::load(p, "tabor-test", 1); }),
              "checkpoint " + p.string() + ": format 'tabor-heap', this build expects 'tabor-test'");
    EXPECT_NE(checkpoint_error([&] { BinaryReader::load(dir_ / "missing.ckp", "tabor-test", 1); })
                  .find("cannot open"),
              std::string::npos);
}

TEST_F(BinaryIo, WrongSectionTagRefused) {
    BinaryWriter w;
    w.begin_section("geometry");
    w.write(1.0);
    w.end_section();
    const fs::path p = dir_ / "s.ckp";
    w.save(p, "tabor-test", 1);
    BinaryReader r = BinaryReader::load(p, "tabor-test", 1);
    EXPECT_EQ(checkpoint_error([&] { r.expect_section("particles"); }),
              "checkpoint " + p.string() + ": section 'particles' expected, found 'geometry'");

    // A plain value where a section should start.
    BinaryWriter w2;
    w2.write(2.0);
    w2.save(p, "tabor-test", 1);
    BinaryReader r2 = BinaryReader::load(p, "tabor-test", 1);
    EXPECT_NE(checkpoint_error([&] { r2.expect_section("particles"); }).find("section 'particles' expected, found no section"),
              std::string::npos);
}

TEST_F(BinaryIo, SectionBoundsEnforced) {
    const fs::path p = dir_ / "b.ckp";
    sample_writer().save(p, "tabor-test", 1);
    BinaryReader r = BinaryReader::load(p, "tabor-test", 1);
    r.expect_section("header");
    EXPECT_EQ(r.read<std::string>(), "uniaxial");
    // Leaving with the uint64 unread.
    EXPECT_NE(checkpoint_error([&] { r.end_section(); }).find("section 'header': 8 bytes left unread"),
              std::string::npos);
    EXPECT_EQ(r.read<std::uint64_t>(), 12345u);
    // Reading past the section end.
    EXPECT_NE(checkpoint_error([&] { r.read<double>(); }).find("runs past the end of section 'header'"),
              std::string::npos);
    r.end_section();
    r.expect_section("particles");
    // Wrong element type for the vector.
    EXPECT_NE(checkpoint_error([&] { r.read_vector<double>(); }).find("vector element size 24 found, 8 expected"),
              std::string::npos);
}

TEST(BinaryWriter, UnbalancedSectionsAreLogicErrors) {
    BinaryWriter w;
    EXPECT_THROW(w.end_section(), std::logic_error);
    w.begin_section("open");
    EXPECT_THROW(w.file_image("x", 1), std::logic_error);
}

TEST(BinaryReader, InMemoryImage) {
    const auto img = sample_writer().file_image("tabor-test", 2);
    BinaryReader r = BinaryReader::from_image(img, "memory", "tabor-test", 2);
    r.expect_section("header");
    EXPECT_EQ(r.read<std::string>(), "uniaxial");
    EXPECT_EQ(checkpoint_error([&] { BinaryReader::from_image(img, "memory", "tabor-test", 1); }),
              "checkpoint memory: version 2, this build reads version 1");
}
