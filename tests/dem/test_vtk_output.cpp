// Tests of the ParaView writers: the XML is parsed back crudely (element counts, attributes,
// array names) and the base64 arrays are decoded and compared bit for bit.
#include "tabor/dem/vtk_output.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace tabor;
using namespace tabor::dem;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
    return n;
}

std::vector<unsigned char> base64_decode(const std::string& s) {
    auto val = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<unsigned char> out;
    int buf = 0, bits = 0;
    for (char c : s) {
        if (c == '=') {  // padding ends a group: drop partial bits
            bits = 0;
            buf = 0;
            continue;
        }
        const int v = val(c);
        if (v < 0) continue;
        buf = (buf << 6) | v;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<unsigned char>((buf >> bits) & 0xff));
        }
    }
    return out;
}

struct Array {
    std::map<std::string, std::string> attrs;
    std::string body;
};

/// All <DataArray ...>body</DataArray> elements, in order.
std::vector<Array> data_arrays(const std::string& xml) {
    std::vector<Array> out;
    std::size_t pos = 0;
    while ((pos = xml.find("<DataArray", pos)) != std::string::npos) {
        const std::size_t tag_end = xml.find('>', pos);
        const std::size_t close = xml.find("</DataArray>", tag_end);
        Array a;
        const std::string tag = xml.substr(pos, tag_end - pos);
        std::size_t q = 0;
        while ((q = tag.find("=\"", q)) != std::string::npos) {
            std::size_t k = tag.rfind(' ', q);
            const std::string key = tag.substr(k + 1, q - k - 1);
            const std::size_t vend = tag.find('"', q + 2);
            a.attrs[key] = tag.substr(q + 2, vend - q - 2);
            q = vend;
        }
        a.body = xml.substr(tag_end + 1, close - tag_end - 1);
        out.push_back(a);
        pos = close;
    }
    return out;
}

/// Decodes a format="binary" body: 12 base64 chars of UInt64 byte count, then the data.
std::vector<unsigned char> decode_binary(const std::string& body, std::uint64_t* nbytes) {
    std::string s;
    for (char c : body)
        if (!std::isspace(static_cast<unsigned char>(c))) s += c;
    const auto head = base64_decode(s.substr(0, 12));  // ceil(8/3)*4 = 12 chars
    EXPECT_EQ(head.size(), 8u);
    std::memcpy(nbytes, head.data(), 8);
    return base64_decode(s.substr(12));
}

const Array* find(const std::vector<Array>& arrays, const std::string& name) {
    for (const auto& a : arrays)
        if (a.attrs.count("Name") && a.attrs.at("Name") == name) return &a;
    return nullptr;
}

class Vtk : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("tabor_test_vtk_" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

}  // namespace

TEST(Base64, Rfc4648Vectors) {
    auto enc = [](std::string_view s) {
        return base64_encode(std::span<const std::byte>(reinterpret_cast<const std::byte*>(s.data()), s.size()));
    };
    EXPECT_EQ(enc(""), "");
    EXPECT_EQ(enc("f"), "Zg==");
    EXPECT_EQ(enc("fo"), "Zm8=");
    EXPECT_EQ(enc("foo"), "Zm9v");
    EXPECT_EQ(enc("foob"), "Zm9vYg==");
    EXPECT_EQ(enc("fooba"), "Zm9vYmE=");
    EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
}

TEST_F(Vtk, ParticlesBase64RoundTrip) {
    const std::vector<Vec3> pos = {{0, 0, 0}, {1e-5, -2e-5, 3.3e-5}, {-0.0, 1.0 / 3.0, 7}};
    const std::vector<double> radius = {1e-5, 2e-5, std::numeric_limits<double>::denorm_min()};
    const std::vector<Vec3> vel = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    const std::vector<std::uint64_t> ids = {0, 42, std::numeric_limits<std::uint64_t>::max()};
    const fs::path p = dir_ / "particles_0001.vtu";
    write_particles_vtu(p, pos, {.scalars = {{"radius", radius}}, .vectors = {{"velocity", vel}}, .ids = {{"id", ids}}});
    ASSERT_TRUE(fs::exists(p));
    EXPECT_FALSE(fs::exists(p.string() + ".tmp." + std::to_string(::getpid())));

    const std::string xml = slurp(p);
    EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"?>", 0), 0u);
    EXPECT_NE(xml.find("type=\"UnstructuredGrid\""), std::string::npos);
    EXPECT_NE(xml.find("header_type=\"UInt64\""), std::string::npos);
    EXPECT_NE(xml.find("NumberOfPoints=\"3\" NumberOfCells=\"3\""), std::string::npos);
    EXPECT_NE(xml.find("<PointData Scalars=\"radius\" Vectors=\"velocity\">"), std::string::npos);
    EXPECT_EQ(count(xml, "<DataArray"), 7u);  // radius, velocity, id, Points, connectivity, offsets, types
    EXPECT_EQ(count(xml, "</DataArray>"), 7u);
    EXPECT_TRUE(xml.ends_with("</VTKFile>\n"));

    const auto arrays = data_arrays(xml);
    const Array* r = find(arrays, "radius");
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->attrs.at("type"), "Float64");
    EXPECT_EQ(r->attrs.at("format"), "binary");
    std::uint64_t nb = 0;
    auto bytes = decode_binary(r->body, &nb);
    ASSERT_EQ(nb, 3 * sizeof(double));
    ASSERT_EQ(bytes.size(), nb);
    EXPECT_EQ(std::memcmp(bytes.data(), radius.data(), nb), 0);

    const Array* v = find(arrays, "velocity");
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->attrs.at("NumberOfComponents"), "3");
    bytes = decode_binary(v->body, &nb);
    ASSERT_EQ(nb, 9 * sizeof(double));
    EXPECT_EQ(std::memcmp(bytes.data(), vel.data(), nb), 0);

    const Array* id = find(arrays, "id");
    ASSERT_NE(id, nullptr);
    EXPECT_EQ(id->attrs.at("type"), "UInt64");
    bytes = decode_binary(id->body, &nb);
    ASSERT_EQ(nb, 3 * sizeof(std::uint64_t));
    EXPECT_EQ(std::memcmp(bytes.data(), ids.data(), nb), 0);

    const Array* pts = find(arrays, "Points");
    ASSERT_NE(pts, nullptr);
    bytes = decode_binary(pts->body, &nb);
    ASSERT_EQ(nb, 9 * sizeof(double));
    EXPECT_EQ(std::memcmp(bytes.data(), pos.data(), nb), 0);

    const Array* types = find(arrays, "types");
    ASSERT_NE(types, nullptr);
    EXPECT_EQ(types->attrs.at("type"), "UInt8");
    bytes = decode_binary(types->body, &nb);
    EXPECT_EQ(bytes, (std::vector<unsigned char>{1, 1, 1}));  // VTK_VERTEX

    const Array* off = find(arrays, "offsets");
    ASSERT_NE(off, nullptr);
    bytes = decode_binary(off->body, &nb);
    std::vector<std::int64_t> o(3);
    ASSERT_EQ(bytes.size(), 24u);
    std::memcpy(o.data(), bytes.data(), 24);
    EXPECT_EQ(o, (std::vector<std::int64_t>{1, 2, 3}));
}

TEST_F(Vtk, ParticlesAscii) {
    const std::vector<Vec3> pos = {{0.1, 0.2, 0.3}, {1, 2, 3}};
    const std::vector<double> r = {1.0 / 3.0, 2e-5};
    const fs::path p = dir_ / "a.vtu";
    write_particles_vtu(p, pos, {.scalars = {{"radius", r}, {"a<b&\"c\"", r}}}, VtkEncoding::ascii);
    const std::string xml = slurp(p);
    EXPECT_EQ(count(xml, "format=\"ascii\""), 6u);
    EXPECT_NE(xml.find("0.33333333333333331 2.0000000000000002e-05"), std::string::npos);
    EXPECT_NE(xml.find("Name=\"a&lt;b&amp;&quot;c&quot;\""), std::string::npos);
    const auto arrays = data_arrays(xml);
    const Array* pts = find(arrays, "Points");
    ASSERT_NE(pts, nullptr);
    std::istringstream s(pts->body);
    std::vector<double> back;
    for (double x; s >> x;) back.push_back(x);
    EXPECT_EQ(back, (std::vector<double>{0.1, 0.2, 0.3, 1, 2, 3}));
    const Array* off = find(arrays, "connectivity");
    ASSERT_NE(off, nullptr);
    EXPECT_NE(off->body.find("0 1"), std::string::npos);
}

TEST_F(Vtk, ParticlesRejectsBadArrays) {
    const std::vector<Vec3> pos(3);
    const std::vector<double> two(2), three(3);
    EXPECT_THROW(write_particles_vtu(dir_ / "x.vtu", pos, {.scalars = {{"r", two}}}), std::invalid_argument);
    EXPECT_THROW(write_particles_vtu(dir_ / "x.vtu", pos, {.scalars = {{"r", three}, {"r", three}}}),
                 std::invalid_argument);
    EXPECT_THROW(write_particles_vtu(dir_ / "x.vtu", pos, {.scalars = {{"", three}}}), std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir_ / "x.vtu"));
    EXPECT_THROW(write_particles_vtu(dir_ / "no_such_dir" / "x.vtu", pos), std::runtime_error);
}

TEST_F(Vtk, EmptyParticleSet) {
    const fs::path p = dir_ / "empty.vtu";
    write_particles_vtu(p, {});
    const std::string xml = slurp(p);
    EXPECT_NE(xml.find("NumberOfPoints=\"0\" NumberOfCells=\"0\""), std::string::npos);
    EXPECT_EQ(count(xml, "<DataArray"), 4u);
}

TEST_F(Vtk, Surface) {
    const std::vector<std::array<Vec3, 3>> tris = {{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                                  {{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}};
    const fs::path p = dir_ / "walls.vtu";
    write_surface_vtu(p, tris);
    const std::string xml = slurp(p);
    EXPECT_NE(xml.find("NumberOfPoints=\"6\" NumberOfCells=\"2\""), std::string::npos);
    const auto arrays = data_arrays(xml);
    std::uint64_t nb = 0;
    const Array* types = find(arrays, "types");
    ASSERT_NE(types, nullptr);
    EXPECT_EQ(decode_binary(types->body, &nb), (std::vector<unsigned char>{5, 5}));  // VTK_TRIANGLE
    const Array* off = find(arrays, "offsets");
    ASSERT_NE(off, nullptr);
    auto bytes = decode_binary(off->body, &nb);
    std::vector<std::int64_t> o(2);
    ASSERT_EQ(bytes.size(), 16u);
    std::memcpy(o.data(), bytes.data(), 16);
    EXPECT_EQ(o, (std::vector<std::int64_t>{3, 6}));
    const Array* pts = find(arrays, "Points");
    ASSERT_NE(pts, nullptr);
    bytes = decode_binary(pts->body, &nb);
    ASSERT_EQ(bytes.size(), 6 * sizeof(Vec3));
    EXPECT_EQ(std::memcmp(bytes.data(), tris.data(), bytes.size()), 0);
}

TEST_F(Vtk, PvdSeriesListsEntries) {
    const fs::path pvd = dir_ / "particles.pvd";
    PvdSeries series(pvd);
    const std::vector<Vec3> pos = {{0, 0, 0}};
    for (int i = 0; i < 3; ++i) {
        const fs::path f = dir_ / ("particles_" + std::to_string(i) + ".vtu");
        write_particles_vtu(f, pos);
        series.add(1e-4 * i, f);
        const std::string xml = slurp(pvd);  // complete after every snapshot
        EXPECT_EQ(count(xml, "<DataSet "), static_cast<std::size_t>(i + 1));
        EXPECT_TRUE(xml.ends_with("</VTKFile>\n"));
    }
    const std::string xml = slurp(pvd);
    EXPECT_NE(xml.find("type=\"Collection\""), std::string::npos);
    EXPECT_NE(xml.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"particles_0.vtu\"/>"), std::string::npos);
    EXPECT_NE(xml.find("timestep=\"0.0001\""), std::string::npos);
    EXPECT_NE(xml.find("file=\"particles_2.vtu\""), std::string::npos);  // relative to the .pvd
    EXPECT_THROW(series.add(0.0, dir_ / "late.vtu"), std::invalid_argument);

    // Subfolder: stored relative to the .pvd directory.
    fs::create_directories(dir_ / "vtu");
    series.add(1.0, dir_ / "vtu" / "p.vtu");
    EXPECT_EQ(series.entries().back().file, "vtu/p.vtu");

    // Restart at t = 1e-4: later entries dropped, file rewritten.
    series.truncate_after(1e-4);
    EXPECT_EQ(series.entries().size(), 2u);
    EXPECT_EQ(count(slurp(pvd), "<DataSet "), 2u);

    // Resume from saved entries.
    PvdSeries resumed(pvd, series.entries());
    resumed.add(2e-4, dir_ / "particles_2.vtu");
    EXPECT_EQ(count(slurp(pvd), "<DataSet "), 3u);
    // No temporary files left behind.
    for (const auto& e : fs::directory_iterator(dir_)) {
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
    }
}
