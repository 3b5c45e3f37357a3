#pragma once
// The table of contact models. Adding a model: write dem/engine/models/<name>.hpp with the shape
// described in contacts.hpp, include it here and add it to ContactModels (the one registration
// row), then teach the scene reader (dem/engine/scene.cpp) and, for grain-based specimens, the
// material reader its keys. Every stage of the step, the rebuild, the critical timestep, the
// energy, the break events, the outputs and the state hash walk this list.
#include <tuple>
#include <type_traits>
#include <utility>

#include "dem/engine/contacts.hpp"
#include "dem/engine/models/linear.hpp"
#include "dem/engine/models/parallel_bond.hpp"
#include "dem/engine/models/rough_joint.hpp"
#include "dem/engine/models/smooth_joint.hpp"

namespace gbmlab::dem {

template <typename... M>
struct ModelList {
  using Tables = std::tuple<typename M::Table...>;
  static constexpr std::size_t size = sizeof...(M);
};

// ---- registration: the models, in the order of their ids (Linear first: the broad phase's contact)
using ContactModels = ModelList<Linear, ParallelBond, SmoothJoint, RoughJoint>;

namespace detail {
template <typename Target, typename List>
struct model_index;
template <typename Target, typename... M>
struct model_index<Target, ModelList<M...>> {
  static constexpr ModelId value = [] {
    ModelId k = 0, found = 0;
    ((std::is_same_v<Target, M> ? (found = k, ++k) : ++k), ...);
    return found;
  }();
  static_assert((std::is_same_v<Target, M> || ...), "not a registered contact model");
};
}  // namespace detail

template <typename M>
inline constexpr ModelId model_id = detail::model_index<M, ContactModels>::value;

// Calls f.template operator()<M>() for every model M, in id order.
template <typename F>
void for_each_model(F&& f) {
  [&]<typename... M>(ModelList<M...>) { (f.template operator()<M>(), ...); }(ContactModels{});
}
// Calls f.template operator()<M>() for the model with this id.
template <typename F>
void visit_model(ModelId id, F&& f) {
  [&]<typename... M>(ModelList<M...>) {
    ModelId k = 0;
    static_cast<void>(((id == k++ ? (f.template operator()<M>(), true) : false) || ...));
  }(ContactModels{});
}

const char* model_name(ModelId id);
ContactKind model_kind(ModelId id);

// All contacts: the shared columns, sorted by (i, j), and one table per model.
struct ContactStore : ContactColumns {
  ContactModels::Tables tables;

  template <typename M>
  typename M::Table& of() { return std::get<typename M::Table>(tables); }
  template <typename M>
  const typename M::Table& of() const { return std::get<typename M::Table>(tables); }
  // The state beyond (Fn, Fs) of contact k.
  ContactState state(std::size_t k) const;
};

inline const char* model_name(ModelId id) {
  const char* name = "?";
  visit_model(id, [&]<typename M>() { name = M::name; });
  return name;
}
inline ContactKind model_kind(ModelId id) {
  ContactKind kind = ContactKind::contact;
  visit_model(id, [&]<typename M>() { kind = M::kind; });
  return kind;
}
inline ContactState ContactStore::state(std::size_t k) const {
  ContactState s;
  visit_model(model[k], [&]<typename M>() { s = M::state(of<M>(), row[k]); });
  return s;
}

}  // namespace gbmlab::dem
