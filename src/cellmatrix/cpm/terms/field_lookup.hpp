// Looking up the lattice field a term or yield energy reads, with errors that name the key.
#pragma once

#include <stdexcept>
#include <string>

#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"

namespace cellmatrix {

// "energy.durotaxis.strain_field" for key "strain_field" of that table.
inline std::string full_key(const ParamValues& values, const std::string& key) {
  return values.path().empty() ? key : values.path() + "." + key;
}

// The SiteField<T> named by the string parameter `key`; InputError (at `key`) if there is no
// such field, it holds another type, or it does not match the lattice. `what` describes the
// content for the message ("principal strains").
template <class T>
const SiteField<T>& field_named(const ParamValues& values, const std::string& key,
                                const TermContext& ctx, const char* what) {
  const std::string name = values.text(key);
  const std::string quoted = "'" + full_key(values, key) + "' = \"" + name + "\"";
  if (!ctx.fields.has(name)) {
    throw values.error(key, quoted + ": no such field (" + what +
                                "; is a substrate or other phase configured to write it?)");
  }
  const SiteField<T>* field = nullptr;
  try {
    field = &ctx.fields.read<T>(name);
  } catch (const std::logic_error&) {
    throw values.error(key, quoted + ": the field does not hold " + what);
  }
  const LatticeGeometry expected(ctx.lattice);
  const LatticeGeometry& actual = field->geometry();
  if (actual.width != expected.width || actual.height != expected.height ||
      actual.halo != expected.halo) {
    throw values.error(key, quoted + ": the field does not match the lattice");
  }
  return *field;
}

}  // namespace cellmatrix
