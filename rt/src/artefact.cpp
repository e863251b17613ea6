// The artefact loader: see artefact.hpp.
#include "ringguard/rt/artefact.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "ringguard/models/artefact_checksum.hpp"

namespace ringguard::rt {

namespace {

using models::ElementType;

// HDF5's automatic error printing off for the lifetime of the object, restored after.
class H5Quiet {
 public:
  H5Quiet() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~H5Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  H5Quiet(const H5Quiet&) = delete;
  H5Quiet& operator=(const H5Quiet&) = delete;

 private:
  H5E_auto2_t func_{nullptr};
  void* data_{nullptr};
};

// The innermost descriptions of the current HDF5 error stack (where the error was
// detected first), then the stack cleared.
std::string h5_error_text() {
  std::string text;
  const auto walk = [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
    auto* s = static_cast<std::string*>(data);
    if (n < 2 && e != nullptr && e->desc != nullptr) {
      if (!s->empty()) *s += "; ";
      *s += e->desc;
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walk, &text);
  H5Eclear2(H5E_DEFAULT);
  return text.empty() ? std::string("no HDF5 error detail") : text;
}

// An HDF5 identifier closed by `Close`.
template <herr_t (*Close)(hid_t)>
class Id {
 public:
  explicit Id(hid_t id = -1) : id_(id) {}
  ~Id() {
    if (id_ >= 0) Close(id_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
};
using FileId = Id<H5Fclose>;
using ObjectId = Id<H5Oclose>;
using DatasetId = Id<H5Dclose>;
using TypeId = Id<H5Tclose>;
using SpaceId = Id<H5Sclose>;
using AttrId = Id<H5Aclose>;

struct Failure {
  ArtefactError error{ArtefactError::kNone};
  std::string message;
};

// A string attribute (fixed or variable length, scalar or one element). false when it is
// absent or not a string; `why` says which.
bool read_string_attribute(hid_t attr, std::string& out, std::string& why) {
  const TypeId type(H5Aget_type(attr));
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING) {
    why = "not a string";
    return false;
  }
  const SpaceId space(H5Aget_space(attr));
  if (!space.ok() || H5Sget_simple_extent_npoints(space.get()) != 1) {
    why = "not a single string";
    return false;
  }
  const htri_t vlen = H5Tis_variable_str(type.get());
  if (vlen > 0) {
    const TypeId mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* p = nullptr;
    if (H5Aread(attr, mem.get(), &p) < 0) {
      why = "unreadable (" + h5_error_text() + ")";
      return false;
    }
    out = p != nullptr ? p : "";
    if (p != nullptr) H5free_memory(p);
    return true;
  }
  const std::size_t n = H5Tget_size(type.get());
  std::string buf(n + 1, '\0');
  if (H5Aread(attr, type.get(), buf.data()) < 0) {
    why = "unreadable (" + h5_error_text() + ")";
    return false;
  }
  out = buf.substr(0, std::strlen(buf.c_str()));
  return true;
}

bool read_string_attribute(hid_t object, const char* name, std::string& out, std::string& why) {
  const htri_t exists = H5Aexists(object, name);
  if (exists <= 0) {
    if (exists < 0) h5_error_text();
    why = "absent";
    return false;
  }
  const AttrId attr(H5Aopen(object, name, H5P_DEFAULT));
  if (!attr.ok()) {
    why = "cannot be opened (" + h5_error_text() + ")";
    return false;
  }
  return read_string_attribute(attr.get(), out, why);
}

// "float32", "int64", "string", … for a message.
std::string describe_type(hid_t t) {
  const std::size_t size = H5Tget_size(t);
  switch (H5Tget_class(t)) {
    case H5T_FLOAT:
      return "float" + std::to_string(8 * size);
    case H5T_INTEGER:
      return std::string(H5Tget_sign(t) == H5T_SGN_NONE ? "uint" : "int") +
             std::to_string(8 * size);
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ARRAY:
      return "array";
    case H5T_ENUM:
      return "enum";
    default:
      return "an HDF5 type of class " + std::to_string(static_cast<int>(H5Tget_class(t)));
  }
}

bool classify(hid_t t, ElementType& out) {
  const std::size_t size = H5Tget_size(t);
  const H5T_class_t cls = H5Tget_class(t);
  if (cls == H5T_FLOAT && size == 8) {
    out = ElementType::kFloat64;
    return true;
  }
  if (cls == H5T_FLOAT && size == 4) {
    out = ElementType::kFloat32;
    return true;
  }
  if (cls == H5T_INTEGER) {
    const H5T_sign_t sign = H5Tget_sign(t);
    if (size == 4 && sign == H5T_SGN_2) {
      out = ElementType::kInt32;
      return true;
    }
    if (size == 1 && sign == H5T_SGN_NONE) {
      out = ElementType::kUInt8;
      return true;
    }
  }
  return false;
}

// Whether every component of an absolute path exists as a link.
bool path_exists(hid_t file, const std::string& path) {
  std::size_t pos = 1;
  while (true) {
    const std::size_t next = path.find('/', pos);
    const std::string part = path.substr(0, next);
    const htri_t e = H5Lexists(file, part.c_str(), H5P_DEFAULT);
    if (e <= 0) {
      if (e < 0) h5_error_text();
      return false;
    }
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

ArtefactError from_schema(models::SchemaFault f) {
  switch (f) {
    case models::SchemaFault::kNone:
      return ArtefactError::kNone;
    case models::SchemaFault::kMissingDataset:
      return ArtefactError::kMissingDataset;
    case models::SchemaFault::kWrongType:
      return ArtefactError::kWrongType;
    case models::SchemaFault::kWrongShape:
      return ArtefactError::kWrongShape;
    case models::SchemaFault::kWrongUnits:
      return ArtefactError::kWrongUnits;
    case models::SchemaFault::kNonFinite:
      return ArtefactError::kNonFinite;
    case models::SchemaFault::kOutOfRange:
      return ArtefactError::kOutOfRange;
    case models::SchemaFault::kNonMonotonic:
      return ArtefactError::kNonMonotonic;
    case models::SchemaFault::kUnknownDataset:
      break;
  }
  return ArtefactError::kInternal;
}

std::string json_escape(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string short_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

// Fills an Artefact step by step (a friend: the Artefact's members are private).
struct ArtefactBuilder {
  std::unique_ptr<Artefact> a{new Artefact()};
  const models::ArtefactSchema& schema = models::artefact_schema();
  std::string path;
  std::string expected_hash;
  bool check_hash{true};
  // Per loaded dataset, parallel to a->named_: stored checksum text and whether present.
  std::vector<std::string> stored_checksum;
  std::vector<std::pair<std::string, std::string>> root_attributes;

  Failure fail(ArtefactError e, const std::string& what) const { return {e, path + ": " + what}; }

  Failure probe_file() {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      const int err = errno;
      if (err == ENOENT || err == ENOTDIR) return fail(ArtefactError::kFileMissing, "no such file");
      return fail(ArtefactError::kFileUnreadable,
                  std::string("cannot stat: ") + std::strerror(err));
    }
    if (S_ISDIR(st.st_mode)) return fail(ArtefactError::kFileUnreadable, "is a directory");
    if (!S_ISREG(st.st_mode)) return fail(ArtefactError::kFileUnreadable, "not a regular file");
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      return fail(ArtefactError::kFileUnreadable,
                  std::string("cannot open for reading: ") + std::strerror(errno));
    }
    char head[8];
    const ssize_t got = ::read(fd, head, sizeof head);
    const int err = errno;
    ::close(fd);
    if (got < 0) {
      return fail(ArtefactError::kFileUnreadable,
                  std::string("cannot read: ") + std::strerror(err));
    }
    a->info_.path = path;
    a->info_.file_bytes = static_cast<std::uint64_t>(st.st_size);
    const htri_t is_h5 = H5Fis_hdf5(path.c_str());
    if (is_h5 < 0) {
      return fail(ArtefactError::kFileUnreadable, "HDF5 cannot probe it (" + h5_error_text() + ")");
    }
    if (is_h5 == 0) {
      return fail(ArtefactError::kNotHdf5, "not an HDF5 file (no HDF5 signature in its " +
                                               std::to_string(st.st_size) + " bytes)");
    }
    return {};
  }

  Failure read_root(hid_t file) {
    // Every root attribute, as text (all of the schema's are strings).
    struct Ctx {
      std::vector<std::pair<std::string, std::string>>* out;
      std::string bad;
    } ctx{&root_attributes, {}};
    const auto visit = [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
      auto* c = static_cast<Ctx*>(data);
      const AttrId attr(H5Aopen(loc, name, H5P_DEFAULT));
      std::string value, why;
      if (!attr.ok() || !read_string_attribute(attr.get(), value, why)) {
        c->bad = std::string(name) + " (" + (attr.ok() ? why : h5_error_text()) + ")";
        return 1;
      }
      c->out->emplace_back(name, value);
      return 0;
    };
    hsize_t idx = 0;
    const herr_t st = H5Aiterate2(file, H5_INDEX_NAME, H5_ITER_INC, &idx, visit, &ctx);
    const auto find = [&](std::string_view name) -> const std::string* {
      for (const auto& [k, v] : root_attributes) {
        if (k == name) return &v;
      }
      return nullptr;
    };
    const std::string* schema_name = find("schema");
    if (schema_name != nullptr && *schema_name == "ringguard.tables_shard") {
      const std::string* i = find("shard_index");
      const std::string* n = find("shard_count");
      return fail(ArtefactError::kNotAnArtefact,
                  "a ring-table shard (" + (i != nullptr ? *i : std::string("?")) + "/" +
                      (n != nullptr ? *n : std::string("?")) +
                      " of `ringguard tables --shard`), not an artefact: merge all shards with "
                      "`ringguard tables merge` and load the merged file");
    }
    if (schema_name == nullptr || *schema_name != schema.name) {
      return fail(
          ArtefactError::kNotAnArtefact,
          "HDF5 file but not a ringguard artefact (root attribute schema = " +
              (schema_name == nullptr ? std::string("absent") : "\"" + *schema_name + "\"") +
              ", expected \"" + std::string(schema.name) + "\")");
    }
    if (st < 0 || !ctx.bad.empty()) {
      if (ctx.bad.empty()) ctx.bad = h5_error_text();
      return fail(ArtefactError::kBadAttribute,
                  "root attribute not readable as a string: " + ctx.bad +
                      " (every root attribute of the schema is a string)");
    }
    const std::string* ver = find("schema_version");
    models::SchemaVersion v;
    if (ver == nullptr || !models::parse_schema_version(*ver, v)) {
      return fail(ArtefactError::kBadAttribute,
                  "root attribute schema_version " +
                      (ver == nullptr ? std::string("absent") : "= \"" + *ver + "\"") +
                      " (expected \"major.minor\", e.g. \"" + models::to_string(schema.version) +
                      "\")");
    }
    const std::string mine = models::to_string(schema.version);
    if (v.major > schema.version.major) {
      return fail(ArtefactError::kSchemaTooNew,
                  "artefact schema " + *ver + " is newer than this loader's " + mine + " (major " +
                      std::to_string(v.major) + " vs " + std::to_string(schema.version.major) +
                      "): update ringguardd");
    }
    if (v.major < schema.version.major) {
      return fail(ArtefactError::kSchemaTooOld,
                  "artefact schema " + *ver + " is older than this loader's " + mine + " (major " +
                      std::to_string(v.major) + " vs " + std::to_string(schema.version.major) +
                      "): regenerate it with `ringguard tables`");
    }
    const int need = models::required_minor(schema);
    if (v.minor < need) {
      return fail(ArtefactError::kSchemaTooOld,
                  "artefact schema " + *ver + " lacks datasets this loader (" + mine +
                      ") requires from minor " + std::to_string(need) +
                      ": regenerate it with `ringguard tables`");
    }
    a->info_.version = v;
    for (const auto& spec : schema.attributes) {
      if (spec.since_minor > v.minor) continue;
      if (find(spec.name) == nullptr) {
        return fail(ArtefactError::kBadAttribute, "required root attribute " +
                                                      std::string(spec.name) + " absent (" +
                                                      std::string(spec.description) + ")");
      }
    }
    if (*find("checksum_algorithm") != models::kArtefactChecksumAlgorithm) {
      return fail(ArtefactError::kBadAttribute,
                  "checksum_algorithm = \"" + *find("checksum_algorithm") + "\", expected \"" +
                      std::string(models::kArtefactChecksumAlgorithm) + "\"");
    }
    auto& info = a->info_;
    info.generator = *find("generator");
    info.generator_version = *find("generator_version");
    info.config_hash = *find("config_hash");
    info.solver_settings = *find("solver_settings");
    if (const std::string* c = find("created_utc")) info.created_utc = *c;
    return {};
  }

  Failure read_datasets(hid_t file) {
    const int minor = a->info_.version.minor;
    for (const auto& spec : schema.datasets) {
      if (spec.since_minor > minor) continue;
      const std::string p(spec.path);
      if (!path_exists(file, p)) continue;  // check_datasets reports it if required
      const ObjectId obj(H5Oopen(file, p.c_str(), H5P_DEFAULT));
      if (!obj.ok()) {
        return fail(ArtefactError::kTruncated,
                    p + ": cannot be opened (" + h5_error_text() + "): file damaged");
      }
      if (H5Iget_type(obj.get()) != H5I_DATASET) {
        return fail(ArtefactError::kWrongType, p + ": not a dataset (expected a " +
                                                   models::to_string(spec.type) + " dataset)");
      }
      const DatasetId set(H5Dopen2(file, p.c_str(), H5P_DEFAULT));
      const TypeId type(H5Dget_type(set.get()));
      const SpaceId space(H5Dget_space(set.get()));
      if (!set.ok() || !type.ok() || !space.ok()) {
        return fail(ArtefactError::kTruncated,
                    p + ": cannot be opened (" + h5_error_text() + "): file damaged");
      }
      ElementType et{};
      if (!classify(type.get(), et)) {
        return fail(ArtefactError::kWrongType, p + ": element type " + describe_type(type.get()) +
                                                   ", expected " + models::to_string(spec.type));
      }
      models::NamedDataset nd;
      nd.path = p;
      nd.values.type = et;
      const H5S_class_t sc = H5Sget_simple_extent_type(space.get());
      if (sc == H5S_SIMPLE) {
        const int rank = H5Sget_simple_extent_ndims(space.get());
        if (rank < 0 || rank > 32) {
          return fail(ArtefactError::kTruncated, p + ": unreadable dataspace: file damaged");
        }
        std::vector<hsize_t> d(static_cast<std::size_t>(rank));
        H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
        nd.values.dims.assign(d.begin(), d.end());
      } else if (sc != H5S_SCALAR) {
        return fail(ArtefactError::kWrongShape, p + ": empty (null) dataspace, expected " +
                                                    std::to_string(spec.rank) + "-d data");
      }
      // A damaged header could claim any size: refuse more data than the file can hold
      // (the writer stores datasets contiguous and uncompressed).
      const std::uint64_t count = nd.values.count();
      const std::uint64_t bytes = count * models::element_size(et);
      if (count != 0 &&
          (bytes / count != models::element_size(et) || bytes > a->info_.file_bytes)) {
        return fail(ArtefactError::kWrongShape,
                    p + ": shape " + models::format_dims(nd.values.dims) + " needs " +
                        std::to_string(bytes) + " bytes, more than the file's " +
                        std::to_string(a->info_.file_bytes));
      }
      const auto n = static_cast<std::size_t>(count);
      herr_t st = 0;
      switch (et) {
        case ElementType::kFloat64: {
          auto& v = a->f64_.emplace_back(n);
          if (n > 0)
            st = H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
          break;
        }
        case ElementType::kInt32: {
          auto& v = a->i32_.emplace_back(n);
          if (n > 0)
            st = H5Dread(set.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
          break;
        }
        case ElementType::kUInt8: {
          auto& v = a->u8_.emplace_back(n);
          if (n > 0)
            st = H5Dread(set.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
          break;
        }
        case ElementType::kFloat32: {
          auto& v = a->f32_.emplace_back(n);
          if (n > 0)
            st = H5Dread(set.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
          break;
        }
      }
      if (st < 0) {
        return fail(ArtefactError::kTruncated,
                    p + ": data cannot be read (" + h5_error_text() + "): truncated or damaged");
      }
      std::string why;
      if (!read_string_attribute(set.get(), "units", nd.values.units, why)) {
        nd.values.units = "(" + why + ")";
      }
      std::string sum;
      if (!read_string_attribute(set.get(), "checksum", sum, why)) sum = "(" + why + ")";
      stored_checksum.push_back(sum);
      a->named_.push_back(std::move(nd));
    }
    // The spans, now that every block is in place (blocks were moved, never copied, so
    // binding after the loop is only for clarity).
    std::size_t kf = 0, ki = 0, ku = 0, ks = 0;
    for (auto& nd : a->named_) {
      switch (nd.values.type) {
        case ElementType::kFloat64:
          nd.values.f64 = a->f64_[kf++];
          break;
        case ElementType::kInt32:
          nd.values.i32 = a->i32_[ki++];
          break;
        case ElementType::kUInt8:
          nd.values.u8 = a->u8_[ku++];
          break;
        case ElementType::kFloat32:
          nd.values.f32 = a->f32_[ks++];
          break;
      }
    }
    const models::SchemaFinding f = models::check_datasets(schema, minor, a->named_);
    if (f.fault != models::SchemaFault::kNone) return fail(from_schema(f.fault), f.message);
    return {};
  }

  Failure verify_checksums(hid_t file) {
    for (std::size_t k = 0; k < a->named_.size(); ++k) {
      const auto& nd = a->named_[k];
      const std::uint64_t computed = models::dataset_checksum(nd.path, nd.values);
      std::uint64_t stored = 0;
      if (!models::parse_checksum_hex(stored_checksum[k], stored)) {
        return fail(ArtefactError::kChecksumMismatch,
                    nd.path + ": checksum attribute " + stored_checksum[k] +
                        " is not 16 hex digits (computed " + models::checksum_hex(computed) + ")");
      }
      if (stored != computed) {
        return fail(ArtefactError::kChecksumMismatch,
                    nd.path + ": checksum mismatch, stored " + stored_checksum[k] + ", computed " +
                        models::checksum_hex(computed) +
                        " (the data changed after it was written)");
      }
      a->checksums_.push_back(stored);
    }
    // Every dataset of the file (a newer minor's too) with its stored checksum.
    struct Ctx {
      std::vector<std::pair<std::string, std::uint64_t>> sets;
      std::string bad;
    } ctx;
    const auto visit = [](hid_t group, const char* name, const H5L_info_t*, void* data) -> herr_t {
      auto* c = static_cast<Ctx*>(data);
      const ObjectId obj(H5Oopen(group, name, H5P_DEFAULT));
      if (!obj.ok()) {
        c->bad = std::string("/") + name + ": cannot be opened (" + h5_error_text() + ")";
        return 1;
      }
      if (H5Iget_type(obj.get()) != H5I_DATASET) return 0;
      std::string text, why;
      std::uint64_t v = 0;
      if (!read_string_attribute(obj.get(), "checksum", text, why) ||
          !models::parse_checksum_hex(text, v)) {
        c->bad = std::string("/") + name + ": no valid checksum attribute";
        return 1;
      }
      c->sets.emplace_back(std::string("/") + name, v);
      return 0;
    };
    if (H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, visit, &ctx) < 0 && ctx.bad.empty()) {
      ctx.bad = "cannot list the datasets (" + h5_error_text() + ")";
    }
    if (!ctx.bad.empty()) return fail(ArtefactError::kChecksumMismatch, ctx.bad);
    for (const auto& [p, v] : ctx.sets) {
      if (models::find_dataset(schema, p) == nullptr ||
          models::find_dataset(schema, p)->since_minor > a->info_.version.minor) {
        a->info_.ignored_datasets.push_back(p);
      }
    }
    const std::uint64_t root = models::root_checksum(ctx.sets, root_attributes);
    std::string stored_text;
    for (const auto& [k, v] : root_attributes) {
      if (k == "checksum") stored_text = v;
    }
    std::uint64_t stored = 0;
    if (!models::parse_checksum_hex(stored_text, stored)) {
      return fail(ArtefactError::kChecksumMismatch,
                  "root checksum attribute \"" + stored_text + "\" is not 16 hex digits");
    }
    if (stored != root) {
      return fail(ArtefactError::kChecksumMismatch,
                  "root checksum mismatch, stored " + stored_text + ", computed " +
                      models::checksum_hex(root) +
                      " (a dataset was added, removed or renamed, a dataset checksum or a root "
                      "attribute changed)");
    }
    a->info_.checksum = root;
    return {};
  }

  [[nodiscard]] const models::DatasetValues& get(std::string_view p) const {
    const models::DatasetValues* v = a->dataset(p);
    if (v == nullptr) throw std::logic_error("artefact: " + std::string(p) + " not loaded");
    return *v;
  }
  [[nodiscard]] double f64(std::string_view p) const { return get(p).f64[0]; }
  [[nodiscard]] int i32(std::string_view p) const { return get(p).i32[0]; }

  Failure bind_views() {
    // Column-major blocks: transpose the file's [rows, cols] C order (checksums are done).
    for (auto& nd : a->named_) {
      const models::DatasetSpec* s = models::find_dataset(schema, nd.path);
      if (s == nullptr || s->memory != models::MemoryLayout::kColumnMajor ||
          nd.values.dims.size() != 2) {
        continue;
      }
      const auto rows = static_cast<std::size_t>(nd.values.dims[0]);
      const auto cols = static_cast<std::size_t>(nd.values.dims[1]);
      std::vector<double> t(rows * cols);
      for (std::size_t i = 0; i < rows; ++i) {
        for (std::size_t j = 0; j < cols; ++j) t[j * rows + i] = nd.values.f64[i * cols + j];
      }
      auto* block = const_cast<double*>(nd.values.f64.data());  // our own storage
      std::copy(t.begin(), t.end(), block);
    }
    auto& e = a->engine_;
    e.ring_nodes = i32("/engine/ring_nodes");
    e.bore_m = f64("/engine/bore_m");
    e.stroke_m = f64("/engine/stroke_m");
    e.conrod_m = f64("/engine/conrod_m");
    e.pin_offset_m = f64("/engine/pin_offset_m");
    e.top_ring_tdc_z_m = f64("/engine/top_ring_tdc_z_m");
    e.ring_axial_width_m = f64("/engine/ring_axial_width_m");
    e.bore_phi_rad = get("/engine/bore_phi_rad").f64;
    e.bore_z_m = get("/engine/bore_z_m").f64;
    if (!(e.conrod_m > e.crank().crank_radius_m + std::abs(e.pin_offset_m))) {
      return fail(ArtefactError::kInvalidModel, "/engine: the crank cannot turn (conrod " +
                                                    short_num(e.conrod_m) +
                                                    " m <= crank radius + |pin offset|)");
    }
    auto& l = a->lubricant_;
    l.density_kg_per_m3 = f64("/lubricant/density_kg_per_m3");
    l.mass_transfer_coefficient_m_per_s = f64("/lubricant/mass_transfer_coefficient_m_per_s");
    l.viscosity_temperature_K = get("/lubricant/viscosity_temperature_K").f64;
    l.dynamic_viscosity_Pa_s = get("/lubricant/dynamic_viscosity_Pa_s").f64;
    l.viscosity_extrapolation =
        models::find_dataset(schema, "/lubricant/viscosity_temperature_K")->extrapolation;
    l.evaporation_temperature_K = get("/lubricant/evaporation_temperature_K").f64;
    l.vapour_pressure_Pa = get("/lubricant/vapour_pressure_Pa").f64;
    l.evaporation_film_rate_m_per_s = get("/lubricant/evaporation_film_rate_m_per_s").f64;
    l.evaporation_extrapolation =
        models::find_dataset(schema, "/lubricant/evaporation_temperature_K")->extrapolation;

    auto& v = a->sapphire_;
    v.order = i32("/sapphire/order");
    v.zone_count = i32("/sapphire/zone_count");
    v.node_count = i32("/sapphire/node_count");
    v.camera_count = i32("/sapphire/camera_count");
    v.stress_point_count = i32("/sapphire/stress_point_count");
    a->camera_period_ = i32("/sapphire/camera_period_steps");
    v.step_s = f64("/sapphire/step_s");
    v.reference_temp_K = f64("/sapphire/reference_temp_K");
    v.transition = get("/sapphire/transition").f64;
    v.input = get("/sapphire/input").f64;
    v.uniform_coords = get("/sapphire/uniform_coords").f64;
    v.node_output = get("/sapphire/node_output").f64;
    v.node_fe_index = get("/sapphire/node_fe_index").i32;
    v.surface_nodes = get("/sapphire/surface_nodes").i32;
    v.wall_inner_nodes = get("/sapphire/wall_inner_nodes").i32;
    v.wall_outer_nodes = get("/sapphire/wall_outer_nodes").i32;
    v.camera_output = get("/sapphire/camera_output").f64;
    v.kalman_gain = get("/sapphire/kalman_gain").f64;
    v.stress_output = get("/sapphire/stress_output").f64;
    v.stress_offset_Pa = get("/sapphire/stress_offset_Pa").f64;
    v.stress_corr_row_begin = get("/sapphire/stress_corr_row_begin").i32;
    v.stress_corr_node = get("/sapphire/stress_corr_node").i32;
    v.stress_corr_Pa_per_K = get("/sapphire/stress_corr_Pa_per_K").f64;
    v.stress_temperature_node = get("/sapphire/stress_temperature_node").i32;
    v.transform_t0_K = f64("/sapphire/transform_t0_K");
    v.transform_dt_K = f64("/sapphire/transform_dt_K");
    v.transform_V_K = get("/sapphire/transform_V_K").f64;
    v.inverse_v0_K = f64("/sapphire/inverse_v0_K");
    v.inverse_dv_K = f64("/sapphire/inverse_dv_K");
    v.inverse_T_K = get("/sapphire/inverse_T_K").f64;
    const auto amb = get("/sapphire/ambient_K").f64;
    for (std::size_t s = 0; s < v.ambient_K.size(); ++s) v.ambient_K[s] = amb[s];
    const auto film = get("/sapphire/film_wall_K").f64;
    for (std::size_t s = 0; s < v.film_wall_K.size(); ++s) v.film_wall_K[s] = film[s];
    auto& lim = v.limits;
    lim.surface_temp_limit_K = f64("/sapphire/limits/surface_temp_limit_K");
    lim.temp_ratio_base_K = f64("/sapphire/limits/temp_ratio_base_K");
    lim.wall_dT_limit_K = f64("/sapphire/limits/wall_dT_limit_K");
    lim.heating_rate_limit_K_per_s = f64("/sapphire/limits/heating_rate_limit_K_per_s");
    lim.heating_rate_window_s = f64("/sapphire/limits/heating_rate_window_s");
    lim.safety_factor = f64("/sapphire/limits/safety_factor");
    lim.strength_temps_K = get("/sapphire/limits/strength_temps_K").f64;
    lim.strength_Pa = get("/sapphire/limits/strength_Pa").f64;
    if (models::validate(v) != models::SapphireStatus::kOk) {
      return fail(ArtefactError::kInvalidModel,
                  "/sapphire: the reduced model fails models::validate (CSR row starts, "
                  "temperature-ratio base >= surface limit, or another cross-field rule)");
    }
    auto& d = a->drive_;
    d.zones_around = i32("/sapphire/drive/zones_around");
    d.zones_axial = i32("/sapphire/drive/zones_axial");
    d.theta_start_rad = f64("/sapphire/drive/theta_start_rad");
    d.z_min_m = f64("/sapphire/drive/z_min_m");
    d.z_max_m = f64("/sapphire/drive/z_max_m");
    d.mesh_z_offset_m = f64("/sapphire/drive/mesh_z_offset_m");
    d.pattern_input = i32("/sapphire/drive/pattern_input") != 0;
    d.pattern_design_W_per_m2 = f64("/sapphire/drive/pattern_design_W_per_m2");
    d.friction_to_bore_fraction = f64("/sapphire/drive/friction_to_bore_fraction");
    d.bore_theta_rad = get("/sapphire/drive/bore_theta_rad").f64;
    d.bore_z_m = get("/sapphire/drive/bore_z_m").f64;
    d.bore_node = get("/sapphire/drive/bore_node").i32;
    if (!(d.bore_theta_rad.back() < 2.0 * std::numbers::pi)) {
      return fail(ArtefactError::kOutOfRange,
                  "/sapphire/drive/bore_theta_rad: the last angle " +
                      short_num(d.bore_theta_rad.back()) +
                      " rad is not below 2 pi (the grid is periodic: 0 and 2 pi are one angle)");
    }
    if (d.input_count() != v.zone_count || !(d.z_max_m > d.z_min_m)) {
      return fail(ArtefactError::kInvalidModel,
                  "/sapphire/drive: " + std::to_string(d.zones_around) + " x " +
                      std::to_string(d.zones_axial) +
                      (d.pattern_input ? " zones + pattern" : " zones") + " over mesh z [" +
                      short_num(d.z_min_m) + ", " + short_num(d.z_max_m) +
                      "] m do not give the reduced model's " + std::to_string(v.zone_count) +
                      " inputs (or z_max <= z_min)");
    }
    return bind_ring();
  }

  // /ring and /ring/estimator: the views, then a RingEstimatorModel on them as the check.
  Failure bind_ring() {
    auto& t = a->ring_;
    const auto axis = [this](const std::string& p, bool uniform, const char* name) {
      return models::AxisView{get(p).f64, uniform, name, "1", {}, {}, 0.0};
    };
    for (const bool up : {true, false}) {
      const std::string g = up ? "/ring/upstroke" : "/ring/downstroke";
      const auto flags = get(g + "/axis_uniform").u8;
      models::FaceTableView& f = up ? t.upstroke : t.downstroke;
      // The names models::RingTables::view() gives its axes.
      f.film = axis(g + "/film_axis", flags[0] != 0, "ln(h/sigma-1)");
      f.supply = axis(g + "/supply_axis", flags[1] != 0, "(psi-psi_det)/(1-psi_det)");
      f.gas = axis(g + "/gas_axis", flags[2] != 0, "g/N");
      f.squeeze = axis(g + "/squeeze_axis", flags[3] != 0, "c/(a+|c|)");
      f.values = get(g + "/values").f32;
      f.flooded_inlet = get(g + "/flooded_inlet").f64;
      f.detach_psi = get(g + "/detach_psi").f64;
      const models::AxisView* axes[] = {&f.film, &f.supply, &f.gas, &f.squeeze};
      const char* names[] = {"film", "supply", "gas", "squeeze"};
      for (int k = 0; k < 4; ++k) {
        if (!axes[k]->uniform) continue;
        // A uniform axis is looked up by division: its nodes must be equally spaced.
        const auto& x = axes[k]->nodes;
        const std::string what = g + "/axis_uniform: the " + names[k] + " axis is flagged uniform";
        if (x.size() < 2) return fail(ArtefactError::kInvalidModel, what + " with < 2 nodes");
        const double step = (x.back() - x.front()) / static_cast<double>(x.size() - 1);
        for (std::size_t i = 1; i < x.size(); ++i) {
          if (std::abs(x[i] - (x.front() + step * static_cast<double>(i))) > 1e-9 * step) {
            return fail(ArtefactError::kInvalidModel,
                        what + " but its nodes are not equally spaced (node " + std::to_string(i) +
                            " = " + short_num(x[i]) + ")");
          }
        }
      }
    }
    const auto table = [this](const char* x0, const char* dx, const char* values, const char* xu,
                              const char* yu) {
      return models::UniformTableView{f64(x0), f64(dx), get(values).f64, true, xu, yu};
    };
    t.asperity = table("/ring/asperity_lambda0", "/ring/asperity_dlambda",
                       "/ring/asperity_ln_N_per_m", "1", "N/m");
    t.viscosity = table("/ring/viscosity_T0_K", "/ring/viscosity_dT_K", "/ring/viscosity_ln_Pa_s",
                        "K", "Pa s");
    t.evaporation = table("/ring/evaporation_T0_K", "/ring/evaporation_dT_K",
                          "/ring/evaporation_ln_m_per_s", "K", "m/s");
    t.sigma_m = f64("/ring/sigma_m");
    t.width_m = f64("/ring/width_m");
    t.curvature_per_m = f64("/ring/curvature_per_m");
    t.below_ring_factor = f64("/ring/below_ring_factor");
    t.boundary_friction = f64("/ring/boundary_friction");
    t.regime_share = f64("/ring/regime_share");

    const auto& e = a->engine_;
    auto& d = a->estimator_;
    auto& g = d.geometry;
    g.nodes = e.ring_nodes;
    g.crank = e.crank();
    g.top_ring_tdc_z_m = e.top_ring_tdc_z_m;
    g.ring_width_m = e.ring_axial_width_m;
    g.elastic_pressure_Pa = f64("/ring/estimator/elastic_pressure_Pa");
    g.ambient_pressure_Pa = f64("/ring/estimator/ambient_pressure_Pa");
    g.bore_axial_nodes = static_cast<int>(e.bore_z_m.size());
    g.bore_z_top_m = f64("/ring/estimator/bore_z_top_m");
    g.bore_z_bottom_m = f64("/ring/estimator/bore_z_bottom_m");
    g.bore_m = e.bore_m;
    g.ring_wear = {f64("/ring/estimator/ring_wear_coefficient"),
                   f64("/ring/estimator/ring_hardness_Pa")};
    g.bore_wear = {f64("/ring/estimator/bore_wear_coefficient"),
                   f64("/ring/estimator/bore_hardness_Pa")};
    d.compliance_m_per_N_per_m = get("/ring/estimator/compliance_m_per_N_per_m").f64;
    d.dry_fit_clearance_m = get("/ring/estimator/dry_fit_clearance_m").f64;
    if (const models::DatasetValues* dist = a->dataset("/ring/estimator/distortion_m")) {
      d.distortion_m = dist->f64;
    }
    if (!(g.bore_z_bottom_m > g.bore_z_top_m)) {
      return fail(ArtefactError::kInvalidModel,
                  "/ring/estimator: bore_z_bottom_m " + short_num(g.bore_z_bottom_m) +
                      " m <= bore_z_top_m " + short_num(g.bore_z_top_m) + " m");
    }
    const models::RingEstimatorModel check(t, d);
    if (!check.ok()) {
      return fail(ArtefactError::kInvalidModel,
                  "/ring: the reduced estimator refuses the tables or ring data: " + check.error());
    }
    return {};
  }

  ArtefactLoadResult run() {
    const H5Quiet quiet;
    ArtefactLoadResult r;
    const auto done = [&r](Failure f) {
      r.error = f.error;
      r.message = std::move(f.message);
      return std::move(r);
    };
    if (Failure f = probe_file(); f.error != ArtefactError::kNone) return done(std::move(f));
    const FileId file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!file.ok()) {
      return done(fail(ArtefactError::kTruncated,
                       "HDF5 signature present but the file cannot be opened (" +
                           std::to_string(a->info_.file_bytes) +
                           " bytes; HDF5: " + h5_error_text() + "): truncated or damaged"));
    }
    if (Failure f = read_root(file.get()); f.error != ArtefactError::kNone) {
      return done(std::move(f));
    }
    if (Failure f = read_datasets(file.get()); f.error != ArtefactError::kNone) {
      return done(std::move(f));
    }
    if (Failure f = verify_checksums(file.get()); f.error != ArtefactError::kNone) {
      return done(std::move(f));
    }
    if (check_hash && a->info_.config_hash != expected_hash) {
      return done(fail(ArtefactError::kConfigHashMismatch,
                       "config hash mismatch: the artefact was made from configuration \"" +
                           a->info_.config_hash + "\", the daemon's configuration is \"" +
                           expected_hash + "\" (regenerate with `ringguard tables`)"));
    }
    if (Failure f = bind_views(); f.error != ArtefactError::kNone) return done(std::move(f));
    r.artefact = std::move(a);
    return r;
  }
};

namespace {

ArtefactLoadResult load(const std::string& path, std::string_view hash, bool check) noexcept {
  try {
    ArtefactBuilder b;
    b.path = path;
    b.expected_hash = std::string(hash);
    b.check_hash = check;
    return b.run();
  } catch (const std::bad_alloc&) {
    ArtefactLoadResult r;
    r.error = ArtefactError::kInternal;
    r.message = path + ": out of memory while loading";
    return r;
  } catch (const std::exception& e) {
    ArtefactLoadResult r;
    r.error = ArtefactError::kInternal;
    r.message = path + ": unexpected failure while loading: " + e.what();
    return r;
  } catch (...) {
    ArtefactLoadResult r;
    r.error = ArtefactError::kInternal;
    r.message = path + ": unexpected failure while loading";
    return r;
  }
}

}  // namespace

const char* to_string(ArtefactError e) noexcept {
  switch (e) {
    case ArtefactError::kNone:
      return "none";
    case ArtefactError::kFileMissing:
      return "file_missing";
    case ArtefactError::kFileUnreadable:
      return "file_unreadable";
    case ArtefactError::kNotHdf5:
      return "not_hdf5";
    case ArtefactError::kTruncated:
      return "truncated";
    case ArtefactError::kNotAnArtefact:
      return "not_an_artefact";
    case ArtefactError::kBadAttribute:
      return "bad_attribute";
    case ArtefactError::kSchemaTooNew:
      return "schema_too_new";
    case ArtefactError::kSchemaTooOld:
      return "schema_too_old";
    case ArtefactError::kMissingDataset:
      return "missing_dataset";
    case ArtefactError::kWrongType:
      return "wrong_type";
    case ArtefactError::kWrongShape:
      return "wrong_shape";
    case ArtefactError::kWrongUnits:
      return "wrong_units";
    case ArtefactError::kNonFinite:
      return "non_finite";
    case ArtefactError::kOutOfRange:
      return "out_of_range";
    case ArtefactError::kNonMonotonic:
      return "non_monotonic";
    case ArtefactError::kChecksumMismatch:
      return "checksum_mismatch";
    case ArtefactError::kConfigHashMismatch:
      return "config_hash_mismatch";
    case ArtefactError::kInvalidModel:
      return "invalid_model";
    case ArtefactError::kInternal:
      return "internal";
  }
  return "?";
}

const models::DatasetValues* Artefact::dataset(std::string_view path) const noexcept {
  for (const auto& nd : named_) {
    if (nd.path == path) return &nd.values;
  }
  return nullptr;
}

std::uint64_t Artefact::dataset_checksum(std::string_view path) const noexcept {
  for (std::size_t k = 0; k < named_.size() && k < checksums_.size(); ++k) {
    if (named_[k].path == path) return checksums_[k];
  }
  return 0;
}

std::uint64_t Artefact::resident_bytes() const noexcept {
  std::uint64_t n = 0;
  for (const auto& nd : named_) n += nd.values.count() * models::element_size(nd.values.type);
  return n;
}

ArtefactLoadResult load_artefact(const std::string& path,
                                 std::string_view expected_config_hash) noexcept {
  return load(path, expected_config_hash, true);
}

ArtefactLoadResult load_artefact_for_inspection(const std::string& path) noexcept {
  return load(path, {}, false);
}

std::string artefact_summary_text(const Artefact& a) {
  const ArtefactInfo& i = a.info();
  const auto& e = a.engine();
  const auto& l = a.lubricant();
  const auto& s = a.sapphire();
  std::string t;
  const auto line = [&t](const std::string& k, const std::string& v) {
    t += "  " + k + std::string(k.size() < 18 ? 18 - k.size() : 1, ' ') + v + "\n";
  };
  t += "artefact " + i.path + "\n";
  line("schema", std::string(models::kArtefactSchemaName) + " " + models::to_string(i.version));
  line("generator", i.generator + " " + i.generator_version);
  line("created_utc", i.created_utc);
  line("config_hash", i.config_hash);
  line("solver_settings", i.solver_settings);
  line("checksum", std::string(models::kArtefactChecksumAlgorithm) + " " +
                       models::checksum_hex(i.checksum) + " (verified)");
  line("size", std::to_string(i.file_bytes) + " bytes on disk, " +
                   std::to_string(a.resident_bytes()) + " bytes of arrays loaded");
  line("engine", "bore " + short_num(e.bore_m * 1e3) + " mm, stroke " +
                     short_num(e.stroke_m * 1e3) + " mm, conrod " + short_num(e.conrod_m * 1e3) +
                     " mm, pin offset " + short_num(e.pin_offset_m * 1e3) + " mm, ring width " +
                     short_num(e.ring_axial_width_m * 1e3) + " mm");
  line("bore grid", std::to_string(e.ring_nodes) + " nodes x " + std::to_string(e.bore_z_m.size()) +
                        " axial cells, z " + short_num(e.bore_z_m.front() * 1e3) + " .. " +
                        short_num(e.bore_z_m.back() * 1e3) + " mm");
  line("viscosity", std::to_string(l.viscosity_temperature_K.size()) + " points, " +
                        short_num(l.viscosity_temperature_K.front()) + " .. " +
                        short_num(l.viscosity_temperature_K.back()) + " K (" +
                        models::to_string(l.viscosity_extrapolation) + " outside)");
  line("evaporation", std::to_string(l.evaporation_temperature_K.size()) + " points, " +
                          short_num(l.evaporation_temperature_K.front()) + " .. " +
                          short_num(l.evaporation_temperature_K.back()) + " K (" +
                          models::to_string(l.evaporation_extrapolation) + " outside)");
  line("sapphire", "order " + std::to_string(s.order) + ", " + std::to_string(s.zone_count) +
                       " heat zones, " + std::to_string(s.node_count) + " node outputs, " +
                       std::to_string(s.camera_count) + " camera zones (every " +
                       std::to_string(a.sapphire_camera_period_steps()) + " steps), " +
                       std::to_string(s.stress_point_count) + " stress points, step " +
                       short_num(s.step_s) + " s, T_ref " + short_num(s.reference_temp_K) + " K");
  line("sapphire limits", "surface " + short_num(s.limits.surface_temp_limit_K) + " K, wall dT " +
                              short_num(s.limits.wall_dT_limit_K) + " K, heating " +
                              short_num(s.limits.heating_rate_limit_K_per_s) +
                              " K/s, safety factor " + short_num(s.limits.safety_factor));
  const auto& r = a.ring_tables();
  const auto face = [](const models::FaceTableView& f) {
    return "X " + std::to_string(f.film.nodes.size()) + " [" + short_num(f.film.nodes.front()) +
           ", " + short_num(f.film.nodes.back()) + "] x eta " +
           std::to_string(f.supply.nodes.size()) + " x G " + std::to_string(f.gas.nodes.size()) +
           " x S " + std::to_string(f.squeeze.nodes.size()) + " (" +
           std::to_string(f.values.size() * sizeof(float)) + " bytes)";
  };
  line("ring upstroke", face(r.upstroke));
  line("ring downstroke", face(r.downstroke));
  line("ring 1-D tables",
       "asperity " + std::to_string(r.asperity.values.size()) + " points from lambda " +
           short_num(r.asperity.x0) + " step " + short_num(r.asperity.dx) + "; viscosity " +
           std::to_string(r.viscosity.values.size()) + " and evaporation " +
           std::to_string(r.evaporation.values.size()) + " points from " +
           short_num(r.viscosity.x0) + " K step " + short_num(r.viscosity.dx) + " K");
  line("ring constants",
       "sigma " + short_num(r.sigma_m * 1e6) + " um, width " + short_num(r.width_m * 1e3) +
           " mm, curvature " + short_num(r.curvature_per_m) + " 1/m, below-ring factor " +
           short_num(r.below_ring_factor) + ", mu_b " + short_num(r.boundary_friction));
  const auto& est = a.ring_estimator_data();
  line("ring estimator", std::to_string(est.geometry.nodes) + " nodes, compliance " +
                             std::to_string(est.geometry.nodes) + " x " +
                             std::to_string(est.geometry.nodes) + ", elastic pressure " +
                             short_num(est.geometry.elastic_pressure_Pa) + " Pa, " +
                             (est.distortion_m.empty() ? "round bore" : "distorted bore"));
  const auto& dr = a.sapphire_drive();
  line("sapphire drive",
       std::to_string(dr.zones_around) + " x " + std::to_string(dr.zones_axial) +
           " heat zones over mesh z " + short_num(dr.z_min_m * 1e3) + " .. " +
           short_num(dr.z_max_m * 1e3) + " mm (deck z - " + short_num(dr.mesh_z_offset_m * 1e3) +
           " mm)" +
           (dr.pattern_input
                ? ", gas pattern input at " + short_num(dr.pattern_design_W_per_m2) + " W/m^2"
                : std::string()) +
           ", friction to bore " + short_num(dr.friction_to_bore_fraction) +
           "; bore temperature grid " + std::to_string(dr.bore_theta_rad.size()) + " angles x " +
           std::to_string(dr.bore_z_m.size()) + " rows over mesh z " +
           short_num(dr.bore_z_m.front() * 1e3) + " .. " + short_num(dr.bore_z_m.back() * 1e3) +
           " mm");
  t += "  datasets (" + std::to_string(a.datasets().size()) + "):\n";
  for (const auto& nd : a.datasets()) {
    t += "    " + nd.path + "  " + models::to_string(nd.values.type) + " " +
         models::format_dims(nd.values.dims) + "  [" + nd.values.units + "]  " +
         std::to_string(nd.values.count() * models::element_size(nd.values.type)) + " B  " +
         models::checksum_hex(a.dataset_checksum(nd.path)) + "\n";
  }
  for (const auto& p : i.ignored_datasets)
    t += "    " + p + "  (not in schema " + models::to_string(models::artefact_schema().version) +
         ": ignored)\n";
  return t;
}

std::string artefact_summary_json(const Artefact& a) {
  const ArtefactInfo& i = a.info();
  const auto& e = a.engine();
  const auto& l = a.lubricant();
  const auto& s = a.sapphire();
  std::string j = "{";
  const auto kv = [&j](const char* k, const std::string& v, bool last = false) {
    j += json_escape(k) + ": " + v + (last ? "" : ", ");
  };
  kv("path", json_escape(i.path));
  kv("file_bytes", std::to_string(i.file_bytes));
  kv("resident_bytes", std::to_string(a.resident_bytes()));
  kv("schema", json_escape(models::kArtefactSchemaName));
  kv("schema_version", json_escape(models::to_string(i.version)));
  kv("generator", json_escape(i.generator));
  kv("generator_version", json_escape(i.generator_version));
  kv("created_utc", json_escape(i.created_utc));
  kv("config_hash", json_escape(i.config_hash));
  kv("solver_settings", json_escape(i.solver_settings));
  kv("checksum_algorithm", json_escape(models::kArtefactChecksumAlgorithm));
  kv("checksum", json_escape(models::checksum_hex(i.checksum)));
  kv("engine", "{\"bore_m\": " + num(e.bore_m) + ", \"stroke_m\": " + num(e.stroke_m) +
                   ", \"conrod_m\": " + num(e.conrod_m) + ", \"pin_offset_m\": " +
                   num(e.pin_offset_m) + ", \"top_ring_tdc_z_m\": " + num(e.top_ring_tdc_z_m) +
                   ", \"ring_axial_width_m\": " + num(e.ring_axial_width_m) +
                   ", \"ring_nodes\": " + std::to_string(e.ring_nodes) +
                   ", \"bore_axial_cells\": " + std::to_string(e.bore_z_m.size()) + "}");
  kv("lubricant",
     "{\"density_kg_per_m3\": " + num(l.density_kg_per_m3) + ", \"viscosity_points\": " +
         std::to_string(l.viscosity_temperature_K.size()) + ", \"viscosity_range_K\": [" +
         num(l.viscosity_temperature_K.front()) + ", " + num(l.viscosity_temperature_K.back()) +
         "], \"evaporation_points\": " + std::to_string(l.evaporation_temperature_K.size()) +
         ", \"evaporation_range_K\": [" + num(l.evaporation_temperature_K.front()) + ", " +
         num(l.evaporation_temperature_K.back()) + "]}");
  kv("sapphire",
     "{\"order\": " + std::to_string(s.order) + ", \"zone_count\": " +
         std::to_string(s.zone_count) + ", \"node_count\": " + std::to_string(s.node_count) +
         ", \"camera_count\": " + std::to_string(s.camera_count) +
         ", \"camera_period_steps\": " + std::to_string(a.sapphire_camera_period_steps()) +
         ", \"stress_point_count\": " + std::to_string(s.stress_point_count) + ", \"step_s\": " +
         num(s.step_s) + ", \"reference_temp_K\": " + num(s.reference_temp_K) + "}");
  const auto& r = a.ring_tables();
  const auto face = [](const models::FaceTableView& f) {
    return "{\"film_nodes\": " + std::to_string(f.film.nodes.size()) + ", \"film_range\": [" +
           num(f.film.nodes.front()) + ", " + num(f.film.nodes.back()) +
           "], \"supply_nodes\": " + std::to_string(f.supply.nodes.size()) +
           ", \"gas_nodes\": " + std::to_string(f.gas.nodes.size()) +
           ", \"squeeze_nodes\": " + std::to_string(f.squeeze.nodes.size()) +
           ", \"values_bytes\": " + std::to_string(f.values.size() * sizeof(float)) + "}";
  };
  kv("ring", "{\"upstroke\": " + face(r.upstroke) + ", \"downstroke\": " + face(r.downstroke) +
                 ", \"asperity_points\": " + std::to_string(r.asperity.values.size()) +
                 ", \"viscosity_points\": " + std::to_string(r.viscosity.values.size()) +
                 ", \"evaporation_points\": " + std::to_string(r.evaporation.values.size()) +
                 ", \"sigma_m\": " + num(r.sigma_m) + ", \"width_m\": " + num(r.width_m) +
                 ", \"curvature_per_m\": " + num(r.curvature_per_m) + ", \"below_ring_factor\": " +
                 num(r.below_ring_factor) + ", \"boundary_friction\": " + num(r.boundary_friction) +
                 ", \"estimator_nodes\": " +
                 std::to_string(a.ring_estimator_data().geometry.nodes) + ", \"distorted_bore\": " +
                 (a.ring_estimator_data().distortion_m.empty() ? "false" : "true") + "}");
  const auto& dr = a.sapphire_drive();
  kv("sapphire_drive", "{\"zones_around\": " + std::to_string(dr.zones_around) +
                           ", \"zones_axial\": " + std::to_string(dr.zones_axial) +
                           ", \"z_min_m\": " + num(dr.z_min_m) + ", \"z_max_m\": " +
                           num(dr.z_max_m) + ", \"mesh_z_offset_m\": " + num(dr.mesh_z_offset_m) +
                           ", \"pattern_input\": " + (dr.pattern_input ? "true" : "false") +
                           ", \"pattern_design_W_per_m2\": " + num(dr.pattern_design_W_per_m2) +
                           ", \"friction_to_bore_fraction\": " + num(dr.friction_to_bore_fraction) +
                           ", \"bore_grid_angles\": " + std::to_string(dr.bore_theta_rad.size()) +
                           ", \"bore_grid_rows\": " + std::to_string(dr.bore_z_m.size()) + "}");
  std::string ign = "[";
  for (std::size_t k = 0; k < i.ignored_datasets.size(); ++k) {
    ign += (k > 0 ? ", " : "") + json_escape(i.ignored_datasets[k]);
  }
  kv("ignored_datasets", ign + "]");
  std::string ds = "[";
  bool first = true;
  for (const auto& nd : a.datasets()) {
    std::string dims = "[";
    for (std::size_t k = 0; k < nd.values.dims.size(); ++k) {
      dims += (k > 0 ? ", " : "") + std::to_string(nd.values.dims[k]);
    }
    ds += std::string(first ? "" : ", ") + "{\"path\": " + json_escape(nd.path) +
          ", \"type\": " + json_escape(models::to_string(nd.values.type)) + ", \"dims\": " + dims +
          "], \"units\": " + json_escape(nd.values.units) + ", \"bytes\": " +
          std::to_string(nd.values.count() * models::element_size(nd.values.type)) +
          ", \"checksum\": " + json_escape(models::checksum_hex(a.dataset_checksum(nd.path))) + "}";
    first = false;
  }
  kv("datasets", ds + "]", true);
  return j + "}";
}

std::string load_result_json(const ArtefactLoadResult& r) {
  if (r.ok()) return "{\"ok\": true, \"artefact\": " + artefact_summary_json(*r.artefact) + "}";
  return "{\"ok\": false, \"error\": " + json_escape(to_string(r.error)) +
         ", \"message\": " + json_escape(r.message) + "}";
}

}  // namespace ringguard::rt
