#include "io/checkpoint.hpp"

#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace pdshell {
namespace {

constexpr char kMagic[8] = {'P', 'D', 'S', 'H', 'C', 'K', 'P', '2'};

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_array(std::ostream& o, const std::vector<T>& v) {
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}

struct Reader {
  std::ifstream& in;
  const std::filesystem::path& path;
  template <class T>
  T get() {
    T v{};
    in.read(reinterpret_cast<char*>(&v), sizeof v);
    if (!in) throw Error(path.string(), "truncated checkpoint");
    return v;
  }
  template <class T>
  void get_array(std::vector<T>& v, std::int64_t n) {
    v.resize(n);
    in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T)));
    if (!in) throw Error(path.string(), "truncated checkpoint");
  }
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const ExplicitState& s) {
  write_file_atomic(path, [&](std::ostream& o) {
    o.write(kMagic, sizeof kMagic);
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
    }
    for (long st : s.output_steps) put(o, std::int64_t(st));
  });
}

ExplicitState read_checkpoint(const std::filesystem::path& path, std::int64_t n_dofs,
                              std::int64_t n_bonds) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "cannot open the restart file");
  char magic[8];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw Error(path.string(), "not a pdshell checkpoint (or one of an older format)");
  Reader r{in, path};
  const auto nd = r.get<std::int64_t>(), nb = r.get<std::int64_t>();
  if (nd != n_dofs || nb != n_bonds)
    throw Error(path.string(), fmt::format("the checkpoint has {} DOFs and {} bonds, the case {} "
                                           "and {}: it was written for another model",
                                           nd, nb, n_dofs, n_bonds));
  ExplicitState s;
  s.step = long(r.get<std::int64_t>());
  const auto ne = r.get<std::int64_t>(), no = r.get<std::int64_t>();
  if (s.step < 0 || ne < 0 || no < 0 || ne > s.step + 1 || no > s.step + 1)
    throw Error(path.string(), "corrupt checkpoint header");
  s.dt = r.get<double>();
  s.time = r.get<double>();
  s.external_work = r.get<double>();
  s.next_output_time = r.get<double>();
  r.get_array(s.q, nd);
  r.get_array(s.v, nd);
  r.get_array(s.intact, nb);
  s.energy.resize(ne);
  for (auto& e : s.energy) {
    e.step = long(r.get<std::int64_t>());
    e.time = r.get<double>(), e.kinetic = r.get<double>(), e.strain = r.get<double>();
    e.external_work = r.get<double>();
    e.contact = r.get<double>();
  }
  s.output_steps.resize(no);
  for (auto& st : s.output_steps) st = long(r.get<std::int64_t>());
  if (in.peek() != std::char_traits<char>::eof())
    throw Error(path.string(), "trailing data after the checkpoint");
  return s;
}

}  // namespace pdshell
