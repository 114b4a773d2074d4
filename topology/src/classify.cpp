#include "csgen/topology/classify.h"

#include "csgen/topology/joint_state.h"

namespace csgen {

std::string_view to_string(VertexLabel l) {
  switch (l) {
    case VertexLabel::NotInContact: return "no contact";
    case VertexLabel::Convex: return "convex";
    case VertexLabel::Concave: return "concave";
    case VertexLabel::Undecided: return "undecided";
  }
  return "?";
}

std::string_view to_string(JointState s) {
  switch (s) {
    case JointState::MinusMinus: return "--";
    case JointState::Minus: return "-";
    case JointState::Straight: return "0";
    case JointState::Plus: return "+";
    case JointState::PlusPlus: return "++";
    case JointState::Folded: return "fold";
  }
  return "?";
}

std::string describe_undecided(const Penetration& p) {
  const std::string a = std::to_string(p.unknown_a_element);
  switch (p.unknown_kind) {
    case Penetration::Kind::CrossesEdge: return "a crossing of edge e" + a;
    case Penetration::Kind::ThroughVertex: return "a pass through vertex v" + a;
    case Penetration::Kind::EndOnEdgeInward: return "an end on edge e" + a + " pointing inwards";
    case Penetration::Kind::EndAtVertexInward: return "an end at vertex v" + a + " pointing inwards";
    case Penetration::Kind::EndInside: return "an end inside A";
    case Penetration::Kind::None: break;
  }
  return "?";
}

std::string describe(const FreenessViolation& v, const Scene& scene) {
  using K = FreenessViolation::Kind;
  const std::string link = "link e" + std::to_string(v.link);
  switch (v.kind) {
    case K::Penetration: {
      const Penetration& p = v.penetration;
      const std::string a = std::to_string(p.a_element), b = std::to_string(p.b_vertex);
      switch (p.kind) {
        case Penetration::Kind::CrossesEdge: return link + " crosses edge e" + a + " of A into its interior";
        case Penetration::Kind::ThroughVertex: return link + " passes through vertex v" + a + " of A into its interior";
        case Penetration::Kind::EndOnEdgeInward:
          return link + " points into A from its end v" + b + " on edge e" + a;
        case Penetration::Kind::EndAtVertexInward:
          return link + " points into A from its end v" + b + " at vertex v" + a;
        case Penetration::Kind::EndInside: return link + " has its end v" + b + " strictly inside A";
        case Penetration::Kind::None: break;
      }
      return link + " meets A's interior";
    }
    case K::SelfContact:
      return "links e" + std::to_string(v.link) + " and e" + std::to_string(v.other_link) + " touch (self-contact)";
    case K::Fold:
      return "links e" + std::to_string(v.link) + " and e" + std::to_string(v.other_link) + " fold onto each other at joint v" +
             std::to_string(v.other_link);
    case K::JointLimit: {
      const JointLimit& lim = scene.chain.joint_limit(static_cast<std::size_t>(v.joint));
      return "joint v" + std::to_string(v.joint) + " turns " + (v.below ? "below its lower limit " : "above its upper limit ") +
             to_exact_string(v.below ? lim.lo_deg : lim.hi_deg) + " deg";
    }
  }
  return "not free";
}

Classification classify_exact(const Scene& scene, const Configuration& configuration, ClassifyScope scope) {
  ExactSigns signs(scene.polygon, scene.chain, configuration);
  return classify(signs, scope);
}

}  // namespace csgen
