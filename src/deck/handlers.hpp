// Helpers shared by the keyword handlers of registry.cpp and keywords_rigid.cpp.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "state.hpp"

namespace neckdyn::deck {

using Handler = std::function<void(CardReader&, DeckState&)>;
using Registry = std::map<std::string, Handler>;

// The id field `field` of `c` as a reference made by the current keyword.
Ref ref_of(const Card& c, const std::string& field, const CardReader& r);
SourceLoc loc_of(const Card& c);

// Reports a field whose value must be zero/blank because the option is not supported; true when
// it was reported.
bool reject_nonzero(CardReader& r, const Card& c, const std::string& field, const std::string& why);
// VAD of a prescribed motion card: 0 velocity, 1 acceleration, 2 displacement (error otherwise).
bool check_vad(CardReader& r, const Card& c);

// Reads the title line of a _TITLE keyword (nothing when `titled` is false).
std::string title_if(CardReader& r, bool titled);

// Registers `name` and `name_TITLE`.
void add_titled(Registry& reg, const std::string& name, void (*f)(CardReader&, DeckState&, bool));

// Claims the MID of `c` and appends the material; false on a duplicate id.
bool add_material(CardReader& r, DeckState& s, const Card& c, const std::string& keyword, MaterialData data);

// The *PART card 2 (PID SECID MID EOSID HGID GRAV ADPOPT TMID), also card 2 of *PART_INERTIA.
const CardSpec& part_card_spec();
// Appends the part of card `c` (read with part_card_spec()); its index, or -1 after an error.
int add_part(CardReader& r, DeckState& s, const std::string& heading, const Card& c);

// *SECTION_DISCRETE, the discrete materials, *ELEMENT_DISCRETE, *ELEMENT_MASS, *MAT_RIGID,
// *PART_INERTIA, the rigid-body constraints, loads and initial velocities.
void add_discrete_rigid_keywords(Registry& reg);

// *SECTION_BEAM (ELFORM 6), *ELEMENT_BEAM, *MAT_GENERAL_NONLINEAR_6DOF_DISCRETE_BEAM (*MAT_119),
// *DEFINE_COORDINATE_NODES, *DEFINE_COORDINATE_SYSTEM (keywords_joint.cpp).
void add_joint_keywords(Registry& reg);

// *SECTION_SHELL, *ELEMENT_SHELL, *MAT_NULL, *SET_SEGMENT, the *CONTACT_ keywords,
// *DATABASE_RCFORC and *DATABASE_SLEOUT (keywords_contact.cpp).
void add_contact_keywords(Registry& reg);
// *CONTROL_DYNAMIC_RELAXATION: the preload phase (keywords_implicit.cpp).
void add_implicit_keywords(Registry& reg);

}  // namespace neckdyn::deck
