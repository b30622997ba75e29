# Regenerates the bad decks of tests/decks/bad (run from that folder: python3 aux/make_bad_decks.py).
# Expected line numbers come from the "#<k" markers in the deck text, not from the reader.
# Writes the bad decks. Each deck text marks the offending lines with "#<k" (k = 1, 2, ...);
# {Lk} in an expectation is replaced by that line's number in the written file.
import re
def f(widths, vals): return "".join(str(v).rjust(w) for w, v in zip(widths, vals)).rstrip()
T = [10]*8
def node(i, x="0.0", y="0.0", z="0.0"): return f([8,16,16,16], [i, x, y, z])
CUBE = [(1,0,0,0),(2,1,0,0),(3,1,1,0),(4,0,1,0),(5,0,0,1),(6,1,0,1),(7,1,1,1),(8,0,1,1)]
def nodes(extra=()):
    return ["*NODE"] + [node(i, f"{x}.0", f"{y}.0", f"{z}.0") for i, x, y, z in CUBE] + list(extra)
TERM = ["*CONTROL_TERMINATION", f(T, ["1.0"])]
SEC = ["*SECTION_SOLID", f(T, [1, 1])]
MAT = ["*MAT_ELASTIC", f(T, [1, "1.0E-6", "1.0E+5", "0.3"])]
PART = ["*PART", "part one", f(T, [1, 1, 1])]
ELEM = ["*ELEMENT_SOLID", f([8,8], [1, 1]), f([8]*8, [1,2,3,4,5,6,7,8])]
def base(*, term=TERM, nodes_=None, sec=SEC, mat=MAT, part=PART, elem=ELEM, extra=()):
    body = ["*KEYWORD"] + list(term) + (nodes() if nodes_ is None else list(nodes_)) + list(sec) + list(mat) + list(part) + list(elem) + list(extra) + ["*END"]
    return body

decks = {}
def deck(name, expects, body):
    decks[name] = (expects, body)

deck("unsupported_keyword", ["unsupported_keyword.k:{L1}:1: error: unsupported keyword *CONTACT_AUTOMATIC_SINGLE_SURFACE"],
     base(extra=["*CONTACT_AUTOMATIC_SINGLE_SURFACE#<1", f(T, [0, 0, 5])]))
deck("bad_node_number", ["bad_node_number.k:{L1}:9: error: *NODE field X: '1.2.3' is not a number (expected a real, e.g. 1.5, 1.0e-3, 1.0+4)"],
     base(nodes_=nodes([node(9, "1.2.3") + "#<1"])))
deck("bad_fortran_exponent", ["bad_fortran_exponent.k:{L1}:25: error: *NODE field Y: '1.0+' is not a number"],
     base(nodes_=nodes([node(9, "0.0", "1.0+") + "#<1"])))
deck("integer_field_with_real", ["integer_field_with_real.k:{L1}:9: error: *ELEMENT_SOLID field PID: '1.5' is not an integer"],
     base(elem=["*ELEMENT_SOLID", f([8,8], [1, "1.5"]) + "#<1", f([8]*8, [1,2,3,4,5,6,7,8])]))
deck("duplicate_node", ["duplicate_node.k:{L2}:1: error: *NODE field NID: duplicate node id 5 (first defined at ", "duplicate_node.k:{L1})"],
     base(nodes_=["*NODE"] + [node(i, f"{x}.0", f"{y}.0", f"{z}.0") + ("#<1" if i == 5 else "") for i, x, y, z in CUBE] + [node(5, "3.0") + "#<2"]))
deck("duplicate_element", ["duplicate_element.k:{L2}:1: error: *ELEMENT_SOLID field EID: duplicate element id 1 (first defined at ", "duplicate_element.k:{L1})"],
     base(elem=["*ELEMENT_SOLID", f([8,8], [1, 1]) + "#<1", f([8]*8, [1,2,3,4,5,6,7,8]), f([8,8], [1, 1]) + "#<2", f([8]*8, [1,2,3,4,5,6,7,8])]))
deck("duplicate_part", ["duplicate_part.k:{L2}:1: error: *PART field PID: duplicate part id 1"],
     base(part=["*PART", "a", f(T, [1, 1, 1]), "*PART", "b", f(T, [1, 1, 1]) + "#<2"]))
deck("duplicate_material", ["duplicate_material.k:{L2}:1: error: *MAT_001 field MID: duplicate material id 1 (first defined at ", "duplicate_material.k:{L1})"],
     base(mat=["*MAT_ELASTIC", f(T, [1, "1.0E-6", "1.0E+5", "0.3"]) + "#<1", "*MAT_001", f(T, [1, "2.0E-6", "1.0E+5", "0.3"]) + "#<2"]))
deck("duplicate_curve", ["duplicate_curve.k:{L2}:1: error: *DEFINE_CURVE field LCID: duplicate curve id 3"],
     base(extra=["*DEFINE_CURVE", f(T, [3]), "0.0, 0.0", "1.0, 1.0", "*DEFINE_CURVE", f(T, [3]) + "#<2", "0.0, 0.0"]))
deck("duplicate_set", ["duplicate_set.k:{L2}:1: error: *SET_NODE_LIST_TITLE field SID: duplicate node set id 4"],
     base(extra=["*SET_NODE_LIST", f(T, [4]), f(T, [1, 2]), "*SET_NODE_LIST_TITLE", "again", f(T, [4]) + "#<2", f(T, [3])]))
deck("missing_material", ["missing_material.k:{L1}:21: error: *PART field MID: material 7 is not defined (defined materials: 1)"],
     base(part=["*PART", "p", f(T, [1, 1, 7]) + "#<1"]))
deck("missing_section", ["missing_section.k:{L1}:11: error: *PART field SECID: section 2 is not defined (defined sections: 1)"],
     base(part=["*PART", "p", f(T, [1, 2, 1]) + "#<1"]))
deck("missing_hourglass", ["missing_hourglass.k:{L1}:41: error: *PART field HGID: hourglass 4 is not defined (defined hourglasses: none)"],
     base(part=["*PART", "p", f(T, [1, 1, 1, 0, 4]) + "#<1"]))
deck("missing_part", ["missing_part.k:{L1}:9: error: *ELEMENT_SOLID field PID: part 9 is not defined (defined parts: 1)"],
     base(elem=["*ELEMENT_SOLID", f([8,8], [1, 9]) + "#<1", f([8]*8, [1,2,3,4,5,6,7,8])]))
deck("missing_node", ["missing_node.k:{L1}:17: error: *ELEMENT_SOLID field N3: node 99 is not defined"],
     base(elem=["*ELEMENT_SOLID", f([8,8], [1, 1]), f([8]*8, [1,2,99,4,5,6,7,8]) + "#<1"]))
deck("missing_curve", ["missing_curve.k:{L1}:31: error: *BOUNDARY_PRESCRIBED_MOTION_NODE field LCID: curve 5 is not defined (defined curves: none)"],
     base(extra=["*BOUNDARY_PRESCRIBED_MOTION_NODE", f(T, [1, 1, 0, 5]) + "#<1"]))
deck("missing_set", ["missing_set.k:{L1}:1: error: *BOUNDARY_SPC_SET field NSID: node set 3 is not defined (defined node sets: none)"],
     base(extra=["*BOUNDARY_SPC_SET", f(T, [3, 0, 1, 1, 1]) + "#<1"]))
deck("missing_set_member", ["missing_set_member.k:{L1}:21: error: *SET_PART_LIST field ID3: part 6 is not defined (defined parts: 1)"],
     base(extra=["*SET_PART_LIST", f(T, [1]), f(T, [1, 0, 6]) + "#<1"]))
deck("repeated_nodes_bad_pattern", ["repeated_nodes_bad_pattern.k:{L1}:1: error: *ELEMENT_SOLID field N1..N8: element 1 has repeated nodes in an unsupported pattern (1 2 3 3 5 6 7 8); supported: 8 distinct nodes (hexahedron) or N1 N2 N3 N4 N5 N5 N6 N6 (wedge)"],
     base(elem=["*ELEMENT_SOLID", f([8,8], [1, 1]), f([8]*8, [1,2,3,3,5,6,7,8]) + "#<1"]))
deck("wedge_ok_and_bad", ["wedge_ok_and_bad.k:{L1}:17: error: *ELEMENT_SOLID field N1..N8: element 3 has repeated nodes in an unsupported pattern (1 2 3 4 5 5 5 5)"],
     base(elem=["*ELEMENT_SOLID", f([8]*10, [2, 1, 1, 2, 3, 4, 5, 5, 6, 6]), f([8]*10, [3, 1, 1, 2, 3, 4, 5, 5, 5, 5]) + "#<1"]))
# Found by the fuzzer (fuzz_deck): a real beyond the int64 range (UBSan: float-cast-overflow).
deck("fuzz_real_beyond_int64", ["fuzz_real_beyond_int64.k:{L1}:31: error: *MAT_ELASTIC field PR: 1.0E+25 is out of range (expected PR >= 0 and PR < 0.5)"],
     base(mat=["*MAT_ELASTIC", f(T, [1, "1.0E-6", "1.0E+25", "1.0E+25"]) + "#<1"]))
deck("pr_out_of_range", ["pr_out_of_range.k:{L1}:31: error: *MAT_ELASTIC field PR: 0.5 is out of range (expected PR >= 0 and PR < 0.5)"],
     base(mat=["*MAT_ELASTIC", f(T, [1, "1.0E-6", "1.0E+5", "0.5"]) + "#<1"]))
OG1 = f(T, [1, "1.1E-6", "0.49"])
deck("ogden_curve_fit", ["ogden_curve_fit.k:{L1}:31: error: *MAT_OGDEN_RUBBER field N: N = 1 (fit to test data) is not supported, give N=0 with MU/ALPHA"],
     base(mat=["*MAT_OGDEN_RUBBER", f(T, [1, "1.1E-6", "0.49", 1]) + "#<1", f(T, [0, 0, 0, 1])]))
deck("ogden_too_many_prony", ["ogden_too_many_prony.k:{L1}:1: error: *MAT_077_O field GI: more than 6 viscoelastic rows (GI, BETAI); at most 6 are supported"],
     base(mat=["*MAT_077_O", OG1, f(T, ["0.1"]), f(T, ["2.0"])] + [f(T, [f"0.0{i}", f"{10**i}.0"]) + ("#<1" if i == 7 else "") for i in range(1, 8)]))
deck("ogden_alpha_zero", ["ogden_alpha_zero.k:{L1}:11: error: *MAT_OGDEN_RUBBER field ALPHA2: MU2 = 0.2 needs a non-zero ALPHA2"],
     base(mat=["*MAT_OGDEN_RUBBER", OG1, f(T, ["0.1", "0.2"]), f(T, ["2.0"]) + "#<1"]))
deck("ogden_frictional_damping", ["ogden_frictional_damping.k:{L1}:51: error: *MAT_OGDEN_RUBBER field G: 0.5 is not supported (frictional damping"],
     base(mat=["*MAT_OGDEN_RUBBER", f(T, [1, "1.1E-6", "0.49", 0, 6, "0.5"]) + "#<1", f(T, ["0.1"]), f(T, ["2.0"])]))
deck("curve_decreasing_abscissa", ["curve_decreasing_abscissa.k:{L2}:1: error: *DEFINE_CURVE field A1: curve 1: abscissa 0.5 is not greater than the previous one, 1 (line {L1}); abscissae must increase strictly"],
     base(extra=["*DEFINE_CURVE", f(T, [1]), f([20,20], ["0.0", "0.0"]), f([20,20], ["1.0", "1.0"]) + "#<1", f([20,20], ["0.5", "2.0"]) + "#<2"]))
deck("curve_without_points", ["curve_without_points.k:{L1}:1: error: *DEFINE_CURVE: curve 2 has no points"],
     base(extra=["*DEFINE_CURVE", f(T, [2]) + "#<1"]))
deck("undefined_parameter", ["undefined_parameter.k:{L1}:1: error: *CONTROL_TERMINATION field ENDTIM: parameter &NOPE is not defined"],
     base(term=["*PARAMETER", f(T, ["R TEND", "1.0"]), "*CONTROL_TERMINATION", "&NOPE#<1"]))
deck("bad_expression", ["bad_expression.k:{L1}:", "error: *PARAMETER_EXPRESSION field EXPRESSION: parameter X: cannot evaluate '2 * (3 +': unexpected end of expression"],
     base(term=["*PARAMETER_EXPRESSION", "R X       2 * (3 +#<1"] + TERM))
deck("expression_unknown_name", ["expression_unknown_name.k:{L1}:15: error: *PARAMETER_EXPRESSION field EXPRESSION: parameter Y: cannot evaluate '1 + &Q': parameter 'Q' is not defined"],
     base(term=["*PARAMETER_EXPRESSION", "R Y       1 + &Q#<1"] + TERM))
deck("parameter_bad_type", ["parameter_bad_type.k:{L1}:1: error: *PARAMETER field PRMR1: 'X TEND' does not start with a type letter R, I or C",
                            "parameter_bad_type.k:{L2}:11: error: *PARAMETER field VAL1: integer parameter N: '2.5' is not an integer"],
     base(term=["*PARAMETER", f(T, ["X TEND", "1.0"]) + "#<1", f(T, ["I N", "2.5"]) + "#<2"] + TERM))
deck("missing_include", ["missing_include.k:{L1}:1: error: *INCLUDE field FILENAME: cannot open include file", "no_such_file.k'"],
     base(extra=["*INCLUDE", "no_such_file.k#<1"]))
deck("include_directory", ["include_directory.k:{L1}:1: error: *INCLUDE field FILENAME: cannot open include file", "': a directory, not a file"],
     base(extra=["*INCLUDE", ".#<1"]))
deck("include_devices", ["include_devices.k:{L1}:1: error: *INCLUDE field FILENAME: cannot open include file '/dev/zero': a character device, not a regular file",
                         "include_devices.k:{L2}:1: error: *INCLUDE field FILENAME: cannot open include file '/dev/urandom': a character device, not a regular file"],
     base(extra=["*INCLUDE", "/dev/zero#<1", "*INCLUDE", "/dev/urandom#<2"]))
deck("expression_too_deep", ["expression_too_deep.k:{L1}:211: error: *PARAMETER_EXPRESSION field EXPRESSION: parameter X: cannot evaluate '((((",
                             "...': nested more than 200 levels deep (parentheses, function calls, signs, powers)"],
     base(term=["*PARAMETER_EXPRESSION", "R X       " + "(" * 250 + "1" + ")" * 250 + "#<1"] + TERM))
deck("error_in_include", ["aux/bad_nodes.inc:3:9: error: *NODE field X: 'x' is not a number",
                          "error_in_include.k:{L1}:21: error: *PART field MID: material 3 is not defined"],
     base(extra=["*INCLUDE", "aux/bad_nodes.inc"], part=["*PART", "p", f(T, [1, 1, 3]) + "#<1"]))
deck("missing_termination", ["missing_termination.k: error: *CONTROL_TERMINATION: missing *CONTROL_TERMINATION (ENDTIM, the end time of the run, is mandatory)"],
     base(term=[]))
deck("no_nodes", ["no_nodes.k: error: *NODE: the deck defines no nodes"],
     ["*KEYWORD"] + TERM + ["*END"])
deck("unsupported_elform", ["unsupported_elform.k:{L1}:11: error: *SECTION_SOLID field ELFORM: ELFORM 10 is not supported (supported: 1 = one-point hexahedron"],
     base(sec=["*SECTION_SOLID", f(T, [1, 10]) + "#<1"]))
deck("unsupported_elform_minus_one", ["unsupported_elform_minus_one.k:{L1}:11: error: *SECTION_SOLID_TITLE field ELFORM: ELFORM -1 is not supported"],
     base(sec=["*SECTION_SOLID_TITLE", "t", f(T, [1, -1]) + "#<1"]))
deck("unsupported_vad", ["unsupported_vad.k:{L1}:21: error: *BOUNDARY_PRESCRIBED_MOTION_SET field VAD: VAD 3 is not supported (supported: 0 velocity, 1 acceleration, 2 displacement)"],
     base(extra=["*SET_NODE_LIST", f(T, [1]), f(T, [1]), "*DEFINE_CURVE", f(T, [1]), "0.0, 0.0", "*BOUNDARY_PRESCRIBED_MOTION_SET", f(T, [1, 1, 3, 1]) + "#<1"]))
deck("unsupported_dof", ["unsupported_dof.k:{L1}:11: error: *BOUNDARY_PRESCRIBED_MOTION_NODE field DOF: DOF 4 is not supported (supported: 1 x, 2 y, 3 z translation)"],
     base(extra=["*DEFINE_CURVE", f(T, [1]), "0.0, 0.0", "*BOUNDARY_PRESCRIBED_MOTION_NODE", f(T, [1, 4, 0, 1]) + "#<1"]))
deck("unsupported_ihq", ["unsupported_ihq.k:{L1}:11: error: *HOURGLASS field IHQ: IHQ 8 is not supported"],
     base(extra=["*HOURGLASS", f(T, [1, 8]) + "#<1"]))
deck("unsupported_spc_cid", ["unsupported_spc_cid.k:{L1}:11: error: *BOUNDARY_SPC_NODE field CID: 2 is not supported (local coordinate systems"],
     base(extra=["*BOUNDARY_SPC_NODE", f(T, [1, 2, 1]) + "#<1"]))
deck("unsupported_part_eos", ["unsupported_part_eos.k:{L1}:31: error: *PART field EOSID: 1 is not supported"],
     base(part=["*PART", "p", f(T, [1, 1, 1, 1]) + "#<1"]))
deck("tab_in_fixed_line", ["tab_in_fixed_line.k:{L1}:2: error: *NODE: tab character in a fixed-column line"],
     base(nodes_=nodes(["9\t1.0\t2.0\t3.0#<1"])))
deck("too_many_free_fields", ["too_many_free_fields.k:{L1}:", "error: *MAT_ELASTIC: 8 fields on a free-format line; the card has 7"],
     base(mat=["*MAT_ELASTIC", "1, 1.0E-6, 1.0E+5, 0.3, 0, 0, 0, 9#<1"]))
deck("data_before_keyword", ["data_before_keyword.k:{L1}: error: data line before any keyword"],
     ["         1         2#<1"] + base())
deck("extra_card_line", ["extra_card_line.k:{L1}:1: error: *CONTROL_TERMINATION: unexpected data line"],
     base(term=TERM + [f(T, ["2.0"]) + "#<1"]))
deck("required_field_blank", ["required_field_blank.k:{L1}:11: error: *MAT_ELASTIC field RO: missing value (the field is required)"],
     base(mat=["*MAT_ELASTIC", f(T, [1, "", "1.0E+5", "0.3"]) + "#<1"]))
deck("database_dt_zero", ["database_dt_zero.k:{L1}:1: error: *DATABASE_GLSTAT field DT: missing value"],
     base(extra=["*DATABASE_GLSTAT", "#<1"]))
deck("multiple_errors", ["multiple_errors.k:{L1}:9: error: *NODE field X: 'abc' is not a number",
                         "multiple_errors.k:{L2}:21: error: *PART field MID: material 9 is not defined",
                         "multiple_errors.k:{L3}:1: error: unsupported keyword *MAT_PIECEWISE_LINEAR_PLASTICITY",
                         "multiple_errors.k:{L4}:25: error: *ELEMENT_SOLID field N4: node 77 is not defined"],
     base(nodes_=nodes([node(9, "abc") + "#<1"]), part=["*PART", "p", f(T, [1, 1, 9]) + "#<2"],
          mat=MAT + ["*MAT_PIECEWISE_LINEAR_PLASTICITY#<3", f(T, [2])],
          elem=["*ELEMENT_SOLID", f([8,8], [1, 1]), f([8]*8, [1,2,3,77,5,6,7,8]) + "#<4"]))
deck("repeated_errors_capped", ["repeated_errors_capped.k:{L1}:9: error: *NODE field X: 'bad' is not a number",
                                "10 more errors of this kind suppressed (first: 'bad' is not a number"],
     base(nodes_=nodes([node(100 + i, "bad") + ("#<1" if i == 0 else "") for i in range(30)])))

# Discrete elements and rigid bodies. Nodes 9 and 10 carry the discrete element; RIGID makes part 1
# (element 1, nodes 1-8) a rigid body.
NODES_D = nodes([node(9, "5.0"), node(10, "6.0")])
DSEC = ["*SECTION_DISCRETE", f(T, [5]), ""]
SPRING = ["*MAT_SPRING_ELASTIC", f(T, [5, "10.0"])]
DPART = ["*PART", "spring", f(T, [5, 5, 5])]
DELEM = ["*ELEMENT_DISCRETE", f([8]*4, [1, 5, 9, 10])]
RIGID = ["*MAT_RIGID", f(T, [1, "1.0E-6", "1.0E+4", "0.3"]), ""]
CURVE1 = ["*DEFINE_CURVE", f(T, [1]), "0.0, 0.0", "1.0, 1.0"]
def discrete(extra=(), dsec=DSEC, mat=SPRING, dpart=DPART, delem=DELEM):
    return base(nodes_=NODES_D, extra=list(dsec) + list(mat) + list(dpart) + list(delem) + list(extra))
def inertia(card3, card4=("1.0", "", "", "1.0", "", "1.0"), mid=1, extra=()):
    return ["*PART_INERTIA", "head", f(T, [1, 1, mid]) + "#<9", card3, f(T, list(card4)), ""] + list(extra)

deck("s04_missing_curve", ["s04_missing_curve.k:{L1}:11: error: *MAT_S04 field LCD: curve 7 is not defined (defined curves: none)"],
     discrete(mat=["*MAT_S04", f(T, [5, 7]) + "#<1"]))
deck("s15_missing_curve", ["s15_missing_curve.k:{L1}:61: error: *MAT_SPRING_MUSCLE field TL: curve 9 is not defined (defined curves: 1)"],
     discrete(mat=["*MAT_SPRING_MUSCLE", f(T, [5, "10.0", "100.0", "", "-1", "300.0", "-9"]) + "#<1", f(T, ["1.0"])], extra=CURVE1))
deck("s15_fmax_zero", ["s15_fmax_zero.k:{L1}:51: error: *MAT_S15 field FMAX: FMAX = 0.0 must be > 0 (peak isometric force)"],
     discrete(mat=["*MAT_S15", f(T, [5, "10.0", "100.0", "", "0.5", "0.0"]) + "#<1", f(T, ["1.0"])]))
deck("s15_fpe_zero_lmax_zero", ["s15_fpe_zero_lmax_zero.k:{L1}:11: error: *MAT_SPRING_MUSCLE field LMAX: LMAX = 0.0 must be > 0 when FPE = 0 (exponential passive force"],
     discrete(mat=["*MAT_SPRING_MUSCLE", f(T, [5, "10.0", "100.0", "", "0.5", "300.0"]), f(T, ["0.0", "0.0", "2.0"]) + "#<1"]))
deck("s03_kt_not_below_k", ["s03_kt_not_below_k.k:{L1}:21: error: *MAT_SPRING_ELASTOPLASTIC field KT: KT = 20.0 must be less than K = 10.0 (expected 0 <= KT < K)"],
     discrete(mat=["*MAT_SPRING_ELASTOPLASTIC", f(T, [5, "10.0", "20.0", "1.0"]) + "#<1"]))
deck("discrete_dro_torsional", ["discrete_dro_torsional.k:{L1}:11: error: *SECTION_DISCRETE field DRO: DRO 1 (torsional spring/damper) is not supported (supported: 0 = translational)"],
     discrete(dsec=["*SECTION_DISCRETE", f(T, [5, 1]) + "#<1", ""]))
deck("discrete_vid", ["discrete_vid.k:{L1}:33: error: *ELEMENT_DISCRETE field VID: 3 is not supported (orientation vectors are not available"],
     discrete(delem=["*ELEMENT_DISCRETE", f([8]*5, [1, 5, 9, 10, 3]) + "#<1"]))
deck("discrete_same_nodes", ["discrete_same_nodes.k:{L1}:25: error: *ELEMENT_DISCRETE field N2: element 1: N1 and N2 are the same node 9; a discrete element needs two distinct nodes"],
     discrete(delem=["*ELEMENT_DISCRETE", f([8]*4, [1, 5, 9, 9]) + "#<1"]))
deck("discrete_part_solid_material", ["discrete_part_solid_material.k:{L1}:21: error: *PART field MID: part 5: material 1 (*MAT_ELASTIC) cannot be used with the discrete section 5 (*SECTION_DISCRETE); expected a discrete material"],
     discrete(mat=[], dpart=["*PART", "spring", f(T, [5, 5, 1]) + "#<1"]))
deck("discrete_element_in_solid_part", ["discrete_element_in_solid_part.k:{L1}:9: error: *ELEMENT_DISCRETE field PID: element 1: part 1 has the solid section 1 (*SECTION_SOLID); a discrete element needs a part with a *SECTION_DISCRETE"],
     discrete(delem=["*ELEMENT_DISCRETE", f([8]*4, [1, 1, 9, 10]) + "#<1"]))
deck("section_both_kinds", ["section_both_kinds.k:{L2}:1: error: *SECTION_DISCRETE field SECID: duplicate section id 1 (first defined at ", "section_both_kinds.k:{L1})"],
     base(sec=["*SECTION_SOLID", f(T, [1, 1]) + "#<1"], extra=["*SECTION_DISCRETE", f(T, [1]) + "#<2", ""]))
deck("extra_node_not_rigid", ["extra_node_not_rigid.k:{L1}:1: error: *CONSTRAINED_EXTRA_NODES_NODE field PID: part 1 is not rigid (its material 1 is *MAT_ELASTIC); extra nodes can only be added to a *MAT_RIGID part"],
     base(nodes_=NODES_D, extra=["*CONSTRAINED_EXTRA_NODES_NODE", f(T, [1, 9]) + "#<1"]))
deck("node_in_two_rigid_bodies", ["node_in_two_rigid_bodies.k:{L1}:21: error: *CONSTRAINED_NODAL_RIGID_BODY field NSID: node 8 belongs to two rigid bodies: "
                                  "nodal rigid body 10 (*CONSTRAINED_NODAL_RIGID_BODY at ", "node_in_two_rigid_bodies.k:{L1}) and rigid part 1 (its *ELEMENT_SOLID 1 at ",
                                  "node_in_two_rigid_bodies.k:{L2}); a node may belong to one rigid body only"],
     base(nodes_=NODES_D, mat=RIGID, elem=["*ELEMENT_SOLID", f([8,8], [1, 1]) + "#<2", f([8]*8, [1,2,3,4,5,6,7,8])],
          extra=["*SET_NODE_LIST", f(T, [3]), f(T, [8, 9]), "*CONSTRAINED_NODAL_RIGID_BODY", f(T, [10, 0, 3]) + "#<1"]))
deck("nodal_rigid_body_missing_set", ["nodal_rigid_body_missing_set.k:{L1}:21: error: *CONSTRAINED_NODAL_RIGID_BODY field NSID: node set 4 is not defined (defined node sets: none)"],
     base(extra=["*CONSTRAINED_NODAL_RIGID_BODY", f(T, [10, 0, 4]) + "#<1"]))
deck("nodal_rigid_body_part_id", ["nodal_rigid_body_part_id.k:{L1}:1: error: *CONSTRAINED_NODAL_RIGID_BODY field PID: nodal rigid body id 1 is also the id of the part defined at ",
                                  "nodal_rigid_body_part_id.k:{L2}; the PID of a nodal rigid body must differ from every *PART id"],
     base(nodes_=NODES_D, part=["*PART", "part one", f(T, [1, 1, 1]) + "#<2"],
          extra=["*SET_NODE_LIST", f(T, [3]), f(T, [9, 10]), "*CONSTRAINED_NODAL_RIGID_BODY", f(T, [1, 0, 3]) + "#<1"]))
deck("rigid_motion_dof4", ["rigid_motion_dof4.k:{L1}:11: error: *BOUNDARY_PRESCRIBED_MOTION_RIGID field DOF: DOF 4 is not supported (supported: 1, 2, 3 translation in x, y, z; 5, 6, 7 rotation about x, y, z, global axes)"],
     base(mat=RIGID, extra=CURVE1 + ["*BOUNDARY_PRESCRIBED_MOTION_RIGID", f(T, [1, 4, 0, 1]) + "#<1"]))
deck("rigid_motion_not_rigid", ["rigid_motion_not_rigid.k:{L1}:1: error: *BOUNDARY_PRESCRIBED_MOTION_RIGID_ID field PID: part 1 is not rigid (its material 1 is *MAT_ELASTIC); *BOUNDARY_PRESCRIBED_MOTION_RIGID_ID needs a *MAT_RIGID part or a nodal rigid body"],
     base(extra=CURVE1 + ["*BOUNDARY_PRESCRIBED_MOTION_RIGID_ID", f([10, 70], [3, "sled"]), f(T, [1, 1, 0, 1]) + "#<1"]))
deck("spc_on_rigid_node", ["spc_on_rigid_node.k:{L1}:1: error: *BOUNDARY_SPC_NODE field NID: node 3 belongs to rigid part 1: an SPC on a node of a rigid body is not supported; constrain the body instead"],
     base(mat=RIGID, extra=["*BOUNDARY_SPC_NODE", f(T, [3, 0, 1]) + "#<1"]))
deck("motion_on_rigid_node", ["motion_on_rigid_node.k:{L1}:1: error: *BOUNDARY_PRESCRIBED_MOTION_SET field NSID: node 1 belongs to rigid part 1: a prescribed nodal motion on a node of a rigid body is not supported (2 of its nodes are in rigid bodies); prescribe the motion of the body with *BOUNDARY_PRESCRIBED_MOTION_RIGID"],
     base(nodes_=NODES_D, mat=RIGID, extra=CURVE1 + ["*SET_NODE_LIST", f(T, [3]), f(T, [1, 2, 9]), "*BOUNDARY_PRESCRIBED_MOTION_SET", f(T, [3, 1, 0, 1]) + "#<1"]))
deck("part_inertia_tm_zero", ["part_inertia_tm_zero.k:{L1}:31: error: *PART_INERTIA field TM: 0.0 is out of range (expected TM > 0)"],
     base(mat=RIGID, part=inertia(f(T, ["0.5", "0.5", "0.5", "0.0"]) + "#<1")))
deck("part_inertia_not_rigid", ["part_inertia_not_rigid.k:{L9}:21: error: *PART_INERTIA field MID: part 1: *PART_INERTIA gives the mass of a rigid body and needs a *MAT_RIGID material; material 1 is *MAT_ELASTIC"],
     base(part=inertia(f(T, ["0.5", "0.5", "0.5", "2.0"]))))
deck("part_inertia_ircs", ["part_inertia_ircs.k:{L1}:41: error: *PART_INERTIA field IRCS: IRCS = 1 (inertia tensor in the local axes of card 6) is not supported"],
     base(mat=RIGID, part=inertia(f(T, ["0.5", "0.5", "0.5", "2.0", 1]) + "#<1")[:-1] + [f(T, ["1.0"]), f(T, ["", "1.0"])]))
deck("mat_rigid_cmo_local", ["mat_rigid_cmo_local.k:{L1}:1: error: *MAT_RIGID field CMO: CMO -1 (constraints in a local system) is not supported (supported: 0 none, 1 global directions)"],
     base(mat=["*MAT_RIGID", f(T, [1, "1.0E-6", "1.0E+4", "0.3"]), f(T, ["-1.0", 0, 0]) + "#<1"]))
deck("initial_velocity_rigid_unknown", ["initial_velocity_rigid_unknown.k:{L1}:1: error: *INITIAL_VELOCITY_RIGID_BODY field PID: PID 9 is neither a part nor a nodal rigid body (rigid parts: 1; nodal rigid bodies: none)"],
     base(mat=RIGID, extra=["*INITIAL_VELOCITY_RIGID_BODY", f(T, [9, "1.0"]) + "#<1"]))
deck("history_discrete_missing", ["history_discrete_missing.k:{L1}:11: error: *DATABASE_HISTORY_DISCRETE field EID: discrete element 7 is not defined (defined discrete elements: 1)"],
     discrete(extra=["*DATABASE_HISTORY_DISCRETE", f(T, [1, 7]) + "#<1"]))

# 6-DOF discrete-beam joints. Nodes 9 and 10 coincide (a zero-length joint); system 7 orients it.
NODES_J = nodes([node(9, "5.0"), node(10, "5.0"), node(11, "6.0")])
JCS = ["*DEFINE_COORDINATE_SYSTEM", f(T, [7, "0.0", "0.0", "0.0", "1.0"]), f(T, ["0.0", "1.0"])]
JSEC = ["*SECTION_BEAM", f(T, [5, 6]), f(T, ["1.0", "1.0", 7])]
JCURVE = ["*DEFINE_CURVE", f(T, [3]), "-1.0, -10.0", "1.0, 10.0"]
JMAT = ["*MAT_119", f(T, [5, "1.0"]), f(T, [3, 3, 3, 3, 3, 3])]
JPART = ["*PART", "joint", f(T, [5, 5, 5])]
JELEM = ["*ELEMENT_BEAM", f([8]*4, [1, 5, 9, 10])]
def joint(cs=JCS, jsec=JSEC, jmat=JMAT, jpart=JPART, jelem=JELEM, extra=()):
    return base(nodes_=NODES_J, extra=list(cs) + list(JCURVE) + list(jsec) + list(jmat) + list(jpart) + list(jelem) + list(extra))

deck("joint_elform_not_6", ["joint_elform_not_6.k:{L1}:11: error: *SECTION_BEAM field ELFORM: ELFORM 2 is not supported (supported: 6 = discrete beam"],
     joint(jsec=["*SECTION_BEAM", f(T, [5, 2]) + "#<1", f(T, ["1.0", "1.0", "1.0"])]))
deck("joint_missing_curve", ["joint_missing_curve.k:{L1}:31: error: *MAT_119 field LCIDRR: curve 99 is not defined (defined curves: 3)"],
     joint(jmat=["*MAT_119", f(T, [5, "1.0"]), f(T, [3, 3, 3, 99, 3, 3]) + "#<1"]))
deck("joint_part_not_119", ["joint_part_not_119.k:{L1}:21: error: *PART field MID: part 5: material 1 (*MAT_ELASTIC) cannot be used with the discrete-beam section 5 (*SECTION_BEAM ELFORM 6); expected *MAT_GENERAL_NONLINEAR_6DOF_DISCRETE_BEAM (*MAT_119)"],
     joint(jpart=["*PART", "joint", f(T, [5, 5, 1]) + "#<1"]))
deck("joint_undefined_orientation", ["joint_undefined_orientation.k:{L1}:25: error: *ELEMENT_BEAM field N2: element 1: nodes 9 and 10 are at the same position and section 5 has CID = 0; the local axes are undefined"],
     joint(jsec=["*SECTION_BEAM", f(T, [5, 6]), f(T, ["1.0", "1.0"])], jelem=["*ELEMENT_BEAM", f([8]*4, [1, 5, 9, 10]) + "#<1"]))
deck("joint_iunld", ["joint_iunld.k:{L1}:41: error: *MAT_GENERAL_NONLINEAR_6DOF_DISCRETE_BEAM field IUNLD: IUNLD 2.0 is not supported (supported: 0 = loading and unloading follow the loading curve"],
     joint(jmat=["*MAT_GENERAL_NONLINEAR_6DOF_DISCRETE_BEAM", f(T, [5, "1.0", "10.0", "10.0", "2.0"]) + "#<1", f(T, [3, 3, 3, 3, 3, 3])]))
deck("joint_unloading_curve", ["joint_unloading_curve.k:{L1}:21: error: *MAT_119 field LCIDTUT: LCIDTUT = 4 differs from LCIDTT = 3: separate unloading curves are not supported"],
     joint(jmat=["*MAT_119", f(T, [5, "1.0"]), f(T, [3, 3, 3, 3, 3, 3]), f(T, [3, 0, 4]) + "#<1"]))
deck("joint_release_flag", ["joint_release_flag.k:{L1}:41: error: *ELEMENT_BEAM field RT1: 1 is not supported (release conditions are not available"],
     joint(jelem=["*ELEMENT_BEAM", f([8]*6, [1, 5, 9, 10, 0, 1]) + "#<1"]))
deck("joint_coordinate_nodes_flag", ["joint_coordinate_nodes_flag.k:{L1}:41: error: *DEFINE_COORDINATE_NODES field FLAG: 1 is not supported (updating the system with its nodes"],
     joint(cs=["*DEFINE_COORDINATE_NODES", f(T, [7, 9, 11, 1, 1]) + "#<1"]))
deck("joint_element_in_solid_part", ["joint_element_in_solid_part.k:{L1}:9: error: *ELEMENT_BEAM field PID: element 1: part 1 has the solid section 1 (*SECTION_SOLID); a beam element needs a part with a *SECTION_BEAM (ELFORM 6)"],
     joint(jelem=["*ELEMENT_BEAM", f([8]*4, [1, 1, 9, 10]) + "#<1"]))

# $NECKDYN directive comments. Part 1 (head) and part 2 (T1) are rigid cubes (elements 1, 2), part 3
# an elastic element (3) on the head's nodes; joint element 5 joins nodes 17 and 18, which are on
# no rigid body. Directives go in `lines` (a "#<k" mark after the text, as elsewhere).
NODES_N = nodes([node(8 + i, f"{x + 3}.0", f"{y}.0", f"{z}.0") for i, x, y, z in CUBE] + [node(17, "9.0"), node(18, "9.0")])
NMAT = RIGID + ["*MAT_ELASTIC", f(T, [2, "1.0E-6", "1.0E+5", "0.3"])]
NPART = ["*PART", "head", f(T, [1, 1, 1]), "*PART", "t1", f(T, [2, 1, 1]), "*PART", "muscle", f(T, [3, 1, 2])]
NELEM = ["*ELEMENT_SOLID", f([8,8], [1, 1]), f([8]*8, [1,2,3,4,5,6,7,8]), f([8,8], [2, 2]), f([8]*8, list(range(9, 17))),
         f([8,8], [3, 3]), f([8]*8, [1,2,3,4,5,6,7,8])]
NJOINT = list(JCS) + list(JCURVE) + list(JSEC) + list(JMAT) + list(JPART) + ["*ELEMENT_BEAM", f([8]*4, [5, 5, 17, 18])]
def neck(*lines):
    return base(nodes_=NODES_N, mat=NMAT, part=NPART, elem=NELEM, extra=NJOINT + list(lines))
HT = ["$NECKDYN HEAD 1", "$NECKDYN T1 2"]

deck("neck_unknown_directive", ["neck_unknown_directive.k:{L1}:10: error: $NECKDYN: unknown directive 'NECK' (known: HEAD, T1, T1_ORIGIN, OCC_JOINT, KINEMATICS_DT, MUSCLE, SEGMENT, CORRIDORS)"],
     neck(*HT, "$NECKDYN NECK 3#<1"))
deck("d3plot_beam_flag", ["d3plot_beam_flag.k:{L1}:21: error: *DATABASE_BINARY_D3PLOT field BEAM: 3 is out of range (expected BEAM >= 0 and BEAM <= 2)"],
     base(extra=["*DATABASE_BINARY_D3PLOT", f(T, ["0.01", 0, 3]) + "#<1"]))
deck("neck_corridors_missing", ["neck_corridors_missing.k:{L1}:20: error: $NECKDYN CORRIDORS field FILE: corridor file ",
                                 "no_such_corridors.csv' does not exist"],
     neck(*HT, "$NECKDYN CORRIDORS no_such_corridors.csv#<1"))
deck("neck_missing_word", ["neck_missing_word.k:{L1}:1: error: $NECKDYN: missing directive word"],
     neck("$neckdyn#<1"))
deck("neck_head_missing_part", ["neck_head_missing_part.k:{L1}:15: error: $NECKDYN HEAD field PID: part 9 is not defined"],
     neck("$NECKDYN HEAD 9#<1", "$NECKDYN T1 2"))
deck("neck_head_not_rigid", ["neck_head_not_rigid.k:{L1}:15: error: $NECKDYN HEAD field PID: part 3 is not a rigid body (the head must be a *MAT_RIGID part)"],
     neck("$NECKDYN head 3#<1", "$NECKDYN T1 2"))
deck("neck_head_not_integer", ["neck_head_not_integer.k:{L1}:15: error: $NECKDYN HEAD field PID: '1.5' is not an integer part id"],
     neck("$NECKDYN HEAD 1.5#<1", "$NECKDYN T1 2"))
deck("neck_head_without_t1", ["neck_head_without_t1.k:{L1}:10: error: $NECKDYN HEAD: needs $NECKDYN T1 too"],
     neck("$NECKDYN HEAD 1#<1"))
deck("neck_head_twice", ["neck_head_twice.k:{L2}:10: error: $NECKDYN HEAD: given twice (first at ", "neck_head_twice.k:{L1})"],
     neck("$NECKDYN HEAD 1#<1", "$NECKDYN T1 2", "$NECKDYN HEAD 1#<2"))
deck("neck_head_is_t1", ["neck_head_is_t1.k:{L1}:10: error: $NECKDYN T1 field PID: part 1 is the same rigid body as the head (part 1)"],
     neck("$NECKDYN HEAD 1", "$NECKDYN T1 1#<1"))
deck("neck_missing_value", ["neck_missing_value.k:{L1}:10: error: $NECKDYN T1: missing value (usage: $NECKDYN T1 <pid>)"],
     neck("$NECKDYN HEAD 1", "$NECKDYN T1#<1"))
deck("neck_extra_token", ["neck_extra_token.k:{L1}:15: error: $NECKDYN T1: unexpected '7' (usage: $NECKDYN T1 <pid>)"],
     neck("$NECKDYN HEAD 1", "$NECKDYN T1 2 7#<1"))
deck("neck_t1_origin_not_on_t1", ["neck_t1_origin_not_on_t1.k:{L1}:20: error: $NECKDYN T1_ORIGIN field NID: node 3 is not a node of the T1 body (part 2)"],
     neck(*HT, "$NECKDYN T1_ORIGIN 3#<1"))
deck("neck_t1_origin_missing_node", ["neck_t1_origin_missing_node.k:{L1}:20: error: $NECKDYN T1_ORIGIN field NID: node 99 is not defined"],
     neck(*HT, "$NECKDYN T1_ORIGIN 99#<1"))
deck("neck_occ_joint_missing", ["neck_occ_joint_missing.k:{L1}:20: error: $NECKDYN OCC_JOINT field EID: *ELEMENT_BEAM 7 is not defined"],
     neck(*HT, "$NECKDYN OCC_JOINT 7#<1"))
deck("neck_occ_joint_not_on_head", ["neck_occ_joint_not_on_head.k:{L1}:20: error: $NECKDYN OCC_JOINT field EID: *ELEMENT_BEAM 5 does not act on the head: neither node 17 nor node 18 is on the head body (part 1)"],
     neck(*HT, "$NECKDYN OCC_JOINT 5#<1"))
deck("neck_kinematics_dt_zero", ["neck_kinematics_dt_zero.k:{L1}:24: error: $NECKDYN KINEMATICS_DT field DT: 0.0 is out of range (expected DT > 0)"],
     neck(*HT, "$NECKDYN KINEMATICS_DT 0.0#<1"))
deck("neck_kinematics_dt_text", ["neck_kinematics_dt_text.k:{L1}:24: error: $NECKDYN KINEMATICS_DT field DT: '1ms' is not a number"],
     neck(*HT, "$NECKDYN KINEMATICS_DT 1ms#<1"))
deck("neck_occ_joint_undefined_node", ["neck_occ_joint_undefined_node.k:{L1}:20: error: $NECKDYN OCC_JOINT field EID: *ELEMENT_BEAM 6 cannot be the C0-C1 joint: its node 99 is not defined",
                                        "neck_occ_joint_undefined_node.k:{L2}:25: error: *ELEMENT_BEAM field N2: node 99 is not defined"],
     neck("*ELEMENT_BEAM", f([8]*4, [6, 5, 1, 99]) + "#<2", *HT, "$NECKDYN OCC_JOINT 6#<1"))
deck("neck_occ_joint_undefined_nodes", ["neck_occ_joint_undefined_nodes.k:{L1}:20: error: $NECKDYN OCC_JOINT field EID: *ELEMENT_BEAM 6 cannot be the C0-C1 joint: its node 98 is not defined"],
     neck("*ELEMENT_BEAM", f([8]*4, [6, 5, 98, 99]), *HT, "$NECKDYN OCC_JOINT 6#<1"))
deck("neck_kinematics_dt_denormal", ["neck_kinematics_dt_denormal.k:{L1}:24: error: $NECKDYN KINEMATICS_DT field DT: 1e-320 gives inf rows of kinematics.csv up to ENDTIM = 1 (at most 1e+06: expected DT >= 1e-06)"],
     neck(*HT, "$NECKDYN KINEMATICS_DT 1e-320#<1"))
deck("neck_kinematics_dt_too_many_rows", ["neck_kinematics_dt_too_many_rows.k:{L1}:24: error: $NECKDYN KINEMATICS_DT field DT: 1.0e-7 gives 1e+07 rows of kinematics.csv up to ENDTIM = 1 (at most 1e+06"],
     neck(*HT, "$NECKDYN KINEMATICS_DT 1.0e-7#<1"))
deck("neck_muscle_bad_side", ["neck_muscle_bad_side.k:{L1}:23: error: $NECKDYN MUSCLE field SIDE: 'X' is not a side (expected L or R)"],
     neck("$NECKDYN MUSCLE 3 scm X#<1"))
deck("neck_muscle_rigid_part", ["neck_muscle_rigid_part.k:{L1}:17: error: $NECKDYN MUSCLE field PID: part 2 is not a deformable solid part"],
     neck("$NECKDYN MUSCLE 2 scm L#<1"))
deck("neck_muscle_part_twice", ["neck_muscle_part_twice.k:{L2}:17: error: $NECKDYN MUSCLE field PID: part 3 is already in a muscle (at ", "neck_muscle_part_twice.k:{L1})"],
     neck("$NECKDYN MUSCLE 3 scm L#<1", "$NECKDYN MUSCLE 3 splenius R#<2"))
deck("neck_muscle_missing_side", ["neck_muscle_missing_side.k:{L1}:", "error: $NECKDYN MUSCLE: missing value (usage: $NECKDYN MUSCLE <pid> <name> <side>)"],
     neck("$NECKDYN MUSCLE 3 scm#<1"))

for name, (expects, body) in decks.items():
    lines = []
    marks = {}
    for raw in body:
        m = re.search(r"#<(\d+)$", raw)
        text = raw[:m.start()] if m else raw
        lines.append((text, m.group(1) if m else None))
    header = [None] * len(expects)
    offset = len(expects)
    for i, (text, k) in enumerate(lines):
        if k: marks["L" + k] = offset + i + 1
    out = ["$ expect: " + e.format(**marks) for e in expects] + [t for t, _ in lines]
    open(name + ".k", "w").write("\n".join(out) + "\n")
open("aux/bad_nodes.inc", "w").write("*KEYWORD\n*NODE\n" + node(20, "x") + "\n*END\n")
print(len(decks))
