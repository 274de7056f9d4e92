// Each kind's functions by PrimitiveKind: a switch over the kinds table, so a new kind's file is
// reached without a case written here.
#include "core/error.h"
#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readFields(PrimitiveKind kind, const Json& node, const std::string& pointer, const std::string& file,
                      PrimitiveDesc& p) {
  switch (kind) {
#define VKM_READ_KIND_(ID, Kind, kind, KIND, array, ANCHOR) \
  case PrimitiveKind::Kind: return read##Kind(node, pointer, file, p);
    VKM_ANALYTIC_KINDS(VKM_READ_KIND_)
#undef VKM_READ_KIND_
  }
  fail(ErrorKind::Internal, file + ": " + pointer + ": an analytic kind without a reader");
}

void place(const Placing& how, PlacedPrimitive& p) {
  switch (how.desc.kind) {
#define VKM_PLACE_KIND_(ID, Kind, kind, KIND, array, ANCHOR) \
  case PrimitiveKind::Kind: return place##Kind(how, p);
    VKM_ANALYTIC_KINDS(VKM_PLACE_KIND_)
#undef VKM_PLACE_KIND_
  }
}

KindExtent extent(const PrimitiveDesc& p) {
  switch (p.kind) {
#define VKM_KIND_EXTENT_(ID, Kind, kind, KIND, array, ANCHOR) \
  case PrimitiveKind::Kind: return kind##Extent(p);
    VKM_ANALYTIC_KINDS(VKM_KIND_EXTENT_)
#undef VKM_KIND_EXTENT_
  }
  return {};
}

}  // namespace vkm::kinds
