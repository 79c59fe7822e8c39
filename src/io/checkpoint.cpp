#include "io/checkpoint.hpp"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/case.hpp"

namespace pdshell {
namespace {

constexpr char kMagic[8] = {'P', 'D', 'S', 'H', 'C', 'K', 'P', '4'};
constexpr std::size_t kNameBytes = 16;

std::uint32_t crc(std::uint32_t c, const void* data, std::size_t n) {
  const auto* p = static_cast<const Bytef*>(data);
  while (n > 0) {  // zlib takes 32-bit lengths
    const uInt k = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    c = static_cast<std::uint32_t>(crc32(c, p, k));
    p += k, n -= k;
  }
  return c;
}

// A CRC-32 over the bytes of trivially copyable values and vectors of them.
struct Hash {
  std::uint32_t c = 0;
  template <class T>
  Hash& add(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    c = crc(c, &v, sizeof v);
    return *this;
  }
  template <class T>
  Hash& add(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    add(std::int64_t(v.size()));
    c = crc(c, v.data(), v.size() * sizeof(T));
    return *this;
  }
  Hash& add(const Vec3& v) { return add(v[0]).add(v[1]).add(v[2]); }
  Hash& add(const std::vector<Vec3>& v) {  // contiguous x, y, z triples
    add(std::int64_t(v.size()));
    if (!v.empty()) c = crc(c, v.data()->data(), v.size() * 3 * sizeof(double));
    return *this;
  }
};

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_array(std::ostream& o, const std::vector<T>& v) {
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}

// Reads from the file's bytes (already checked against the checksum).
struct Reader {
  const std::string& buf;
  std::size_t pos;
  const std::filesystem::path& path;
  void need(std::size_t n) {
    if (n > buf.size() - pos) throw Error(path.string(), "truncated checkpoint");
  }
  template <class T>
  T get() {
    T v{};
    need(sizeof v);
    std::memcpy(&v, buf.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  template <class T>
  void get_array(std::vector<T>& v, std::int64_t n) {
    if (n < 0 || std::uint64_t(n) > (buf.size() - pos) / sizeof(T))
      throw Error(path.string(), "truncated checkpoint");
    v.resize(n);
    std::memcpy(v.data(), buf.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

}  // namespace

Fingerprint case_fingerprint(const Case& c) {
  const PointCloud& cl = c.cloud;
  Hash geometry, thickness, material, model, loads;
  geometry.add(cl.x).add(cl.fictitious).add(cl.owner_point).add(cl.owner_part).add(cl.owner_area);
  geometry.add(cl.owner_normal).add(cl.owner_tangent);
  for (const auto& g : cl.ghosts) {
    geometry.add(g.point).add(g.partner).add(g.sign);
    if (g.rotated) geometry.add(g.rot);
  }
  for (const auto& p : cl.parts) geometry.add(p.spacing).add(p.horizon_factor);
  thickness.add(cl.owner_thickness);
  for (const auto& m : cl.materials)
    material.add(m.E).add(m.nu).add(m.alpha).add(m.rho).add(m.ks).add(m.Gc);
  material.add(cl.owner_material);
  const ModelOptions& o = c.model;
  model.add(o.k0).add(o.lattice_correction).add(o.surface_correction).add(o.shear_stabilization).add(o.drilling_factor).add(o.join_angle).add(o.tension_only_breaking);
  model.add(o.damage_from_mechanical_strain);
  if (o.curvature_coupling) model.add(o.curvature_coupling);  // (older checkpoints stay valid)
  if (o.drilling_variational) model.add(o.drilling_variational).add(o.drilling_variational);
  if (o.dilatation_correction) model.add(o.dilatation_correction).add(2.0);
  if (o.shear_correction) model.add(o.shear_correction).add(3.0);
  for (const auto& cr : o.cracks) model.add(cr[0]).add(cr[1]);
  loads.add(c.f_ext).add(c.fixed).add(c.prescribed).add(cl.temperature);
  const ExplicitSettings& ex = c.explicit_dynamics;
  for (const auto& [t, f] : ex.history) loads.add(t).add(f);
  for (const auto& tl : ex.temperature) {
    loads.add(tl.dT);
    for (const auto& [t, f] : tl.history) loads.add(t).add(f);
  }
  for (const auto& pl : ex.contact) loads.add(pl.point).add(pl.normal).add(pl.stiffness).add(pl.stiffness_factor);
  return {{"geometry", geometry.c}, {"thickness", thickness.c}, {"material", material.c},
          {"model", model.c}, {"loads", loads.c}};
}

void write_checkpoint(const std::filesystem::path& path, const ExplicitState& s,
                      const Fingerprint& fp) {
  std::ostringstream o(std::ios::binary);
  o.write(kMagic, sizeof kMagic);
  put(o, std::uint32_t(fp.size()));
  for (const auto& [name, value] : fp) {
    char buf[kNameBytes] = {};
    std::memcpy(buf, name.data(), std::min(name.size(), kNameBytes - 1));
    o.write(buf, sizeof buf);
    put(o, value);
  }
  put(o, std::int64_t(s.q.size()));
  put(o, std::int64_t(s.intact.size()));
  put(o, std::int64_t(s.step));
  put(o, std::int64_t(s.energy.size()));
  put(o, std::int64_t(s.output_steps.size()));
  put(o, s.dt);
  put(o, s.time);
  put(o, s.external_work);
  put(o, s.next_output_time);
  put_array(o, s.q);
  put_array(o, s.v);
  put_array(o, s.intact);
  for (const auto& e : s.energy) {
    put(o, std::int64_t(e.step));
    put(o, e.time), put(o, e.kinetic), put(o, e.strain), put(o, e.external_work);
    put(o, e.contact);
    put(o, std::int64_t(e.reactions.size()));
    put_array(o, e.reactions);
  }
  for (long st : s.output_steps) put(o, std::int64_t(st));
  const std::string bytes = o.str();
  const std::uint32_t sum = crc(0, bytes.data(), bytes.size());
  write_file_atomic(path, [&](std::ostream& out) {
    out.write(bytes.data(), std::streamsize(bytes.size()));
    put(out, sum);
  });
}

ExplicitState read_checkpoint(const std::filesystem::path& path, std::int64_t n_dofs,
                              std::int64_t n_bonds, const Fingerprint& fp) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(path.string(), "is a directory, not a checkpoint file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "cannot open the restart file");
  std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < sizeof kMagic || std::memcmp(buf.data(), kMagic, sizeof kMagic) != 0)
    throw Error(path.string(), "not a pdshell checkpoint (or one of an older format)");
  if (buf.size() < sizeof kMagic + 2 * sizeof(std::uint32_t))
    throw Error(path.string(), "truncated checkpoint");
  std::uint32_t stored;
  std::memcpy(&stored, buf.data() + buf.size() - sizeof stored, sizeof stored);
  buf.resize(buf.size() - sizeof stored);
  if (crc(0, buf.data(), buf.size()) != stored)
    throw Error(path.string(), "checksum mismatch: the checkpoint is corrupt or truncated");
  Reader r{buf, sizeof kMagic, path};
  const auto n_fp = r.get<std::uint32_t>();
  if (n_fp > 64) throw Error(path.string(), "corrupt checkpoint header");
  Fingerprint file_fp;
  for (std::uint32_t i = 0; i < n_fp; ++i) {
    r.need(kNameBytes);
    std::string name(buf.data() + r.pos, kNameBytes);
    name.resize(std::strlen(name.c_str()));
    r.pos += kNameBytes;
    file_fp.push_back({name, r.get<std::uint32_t>()});
  }
  const auto nd = r.get<std::int64_t>(), nb = r.get<std::int64_t>();
  if (nd != n_dofs || nb != n_bonds)
    throw Error(path.string(), fmt::format("the checkpoint has {} DOFs and {} bonds, the case {} "
                                           "and {}: it was written for another model",
                                           nd, nb, n_dofs, n_bonds));
  if (!fp.empty()) {
    std::vector<std::string> differ;
    for (const auto& [name, value] : fp) {
      bool same = false;
      for (const auto& [fn, fv] : file_fp) same = same || (fn == name && fv == value);
      if (!same) differ.push_back(name);
    }
    if (!differ.empty()) {
      std::string list;
      for (std::size_t i = 0; i < differ.size(); ++i)
        list += (i == 0 ? "" : i + 1 == differ.size() ? " and " : ", ") + differ[i];
      throw Error(path.string(), "it was written for another model: the " + list +
                                     (differ.size() > 1 ? " differ" : " differs") +
                                     " from the case's (restart with the case and settings "
                                     "that wrote it)");
    }
  }
  ExplicitState s;
  s.step = long(r.get<std::int64_t>());
  const auto ne = r.get<std::int64_t>(), no = r.get<std::int64_t>();
  if (s.step < 0 || ne < 0 || no < 0 || ne > s.step + 1 || no > s.step + 1)
    throw Error(path.string(), "corrupt checkpoint header");
  s.dt = r.get<double>();
  s.time = r.get<double>();
  s.external_work = r.get<double>();
  s.next_output_time = r.get<double>();
  if (!(s.dt > 0.0) || !std::isfinite(s.time)) throw Error(path.string(), "corrupt checkpoint header");
  r.get_array(s.q, nd);
  r.get_array(s.v, nd);
  r.get_array(s.intact, nb);
  s.energy.resize(ne);
  for (auto& e : s.energy) {
    e.step = long(r.get<std::int64_t>());
    e.time = r.get<double>(), e.kinetic = r.get<double>(), e.strain = r.get<double>();
    e.external_work = r.get<double>();
    e.contact = r.get<double>();
    const auto nr = r.get<std::int64_t>();
    if (nr < 0 || nr > 6 * (std::int64_t(nd) / 6 + 1))
      throw Error(path.string(), "corrupt checkpoint (energy row)");
    r.get_array(e.reactions, nr);
  }
  s.output_steps.resize(no);
  for (auto& st : s.output_steps) st = long(r.get<std::int64_t>());
  if (r.pos != buf.size()) throw Error(path.string(), "trailing data after the checkpoint");
  return s;
}

}  // namespace pdshell
