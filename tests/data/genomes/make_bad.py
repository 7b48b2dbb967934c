#!/usr/bin/python3
"""Derive the bad genome files from good_small.json, one defect each, and
write expected.tsv: file <TAB> a text the load error must contain.

tests/test_io_genome.c loads every file listed in expected.tsv and checks
the error names the file and contains that text.  Run this again (from this
directory) after changing good_small.json or the format; the files are
committed so the tests do not need Python.
"""
import re

good = open("good_small.json").read()
cases = []


def sub(text, old, new, count=1):
    assert text.count(old) >= count, old
    return text.replace(old, new, count)


def node_line(n):
    """Index span of node n's entry (from its '{"id": n' to the next node)."""
    start = good.index('{"id": %d,' % n)
    nxt = good.find('{"id": %d,' % (n + 1))
    end = nxt if nxt >= 0 else good.rindex("]")
    return start, end


def case(name, text, expect):
    cases.append((name, expect))
    with open(name, "wb") as f:
        f.write(text if isinstance(text, bytes) else text.encode())


case("bad_not_json.json", "this is not JSON\n", "not valid JSON")
case("bad_truncated.json", good[:900], "unexpected end of file")
case("bad_empty.json", "", "empty file")
case("bad_trailing.json", good + "}\n", "not valid JSON")
case("bad_nul.json", good[:40].encode() + b"\0" + good[41:].encode(), "NUL byte")
case("bad_root_array.json", "[1, 2]\n", "not a JSON object")
case("bad_format.json", sub(good, '"gnp-tsrl-genome"', '"gnp-genome"'), '"format" is "gnp-genome"')
case("bad_version.json", sub(good, '"format_version": 1', '"format_version": 2'), "format_version 2")
case("bad_unknown_field.json", sub(good, '"fitness"', '"fitnes": 1,\n  "fitness"'),
     'unknown field "fitnes"')
case("bad_dup_field.json", sub(good, '"seed": 1,', '"seed": 1,\n  "seed": 2,'),
     'field "seed" appears twice')
case("bad_name.json", sub(good, '"small-5"', '"small 5!"'), 'name "small 5!"')
case("bad_fitness.json", sub(good, '"fitness": 0.125', '"fitness": "high"'),
     '"fitness" must be a number or null')
case("bad_seed_negative.json", sub(good, '"seed": 1,', '"seed": -1,'), '"seed" = -1 out of range')
case("bad_config.json", re.sub(r'"config": \{[^}]*\}', '"config": []', good),
     '"config" must be an object')
case("bad_subnodes.json", sub(good, '"subnodes": 2', '"subnodes": 3'),
     "this build has GNP_SUBNODES = 2")
case("bad_connections.json", sub(good, '"connections": 2', '"connections": 1'),
     "this build has GNP_CONNECTIONS = 2")
case("bad_n_nodes.json", sub(good, '"n_nodes": 5', '"n_nodes": 300'), '"n_nodes" = 300 outside 2..')
s, e = node_line(4)
case("bad_extra_node.json",
     good[:e] + ',\n    {"id": 5, "kind": "start", "next": 1}\n' + good[e:].lstrip(),
     '"nodes" has 6 entries but "n_nodes" is 5')
case("bad_missing_kind.json", sub(good, '{"id": 2, "kind": "processing", ', '{"id": 2, '),
     'node 2: missing field "kind"')
case("bad_kind.json", sub(good, '{"id": 3, "kind": "judgment"', '{"id": 3, "kind": "jugdment"'),
     'node 3: unknown kind "jugdment"')
case("bad_id_order.json", sub(good, '{"id": 3,', '{"id": 4,'), 'node 3: "id" is 4')
s, e = node_line(2)
case("bad_second_start.json", good[:s] + '{"id": 2, "kind": "start", "next": 1},\n    ' + good[e:],
     'node 2: kind "start" not allowed here')
case("bad_start_next.json", sub(good, '"kind": "start", "next": 1', '"kind": "start", "next": 0'),
     "node 0: next is 0")
case("bad_type_speed.json", sub(good, '"speed": 5,', '"speed": "5",'),
     'node 1 sub 0: "speed" must be an integer, not a string')
case("bad_q_range.json", sub(good, '"q": 2048,', '"q": 40000,'),
     'node 1 sub 0: "q" = 40000 out of range -32768..32767')
case("bad_q_fraction.json", sub(good, '"q": 2048,', '"q": 0.5,'),
     'node 1 sub 0: "q" must be an integer, not 0.5')
case("bad_speed_range.json", sub(good, '"speed": 5,', '"speed": 11,'),
     "node 1 sub 0: speed 11 out of range -10..10")
case("bad_wheel.json", sub(good, '"wheel": "left", "speed": 10', '"wheel": "middle", "speed": 10'),
     'node 2 sub 1: "wheel" must be "right" or "left"')
case("bad_sensor.json", sub(good, '"sensor": 2,', '"sensor": 8,'),
     "node 3 sub 0: sensor 8 out of range 0..7")
case("bad_beta_ge_alpha.json", sub(good, '"beta": 300, "alpha": 700', '"beta": 300, "alpha": 200'),
     "node 3 sub 1: beta >= alpha (beta 300, alpha 200)")
case("bad_alpha_range.json", sub(good, '"beta": 300, "alpha": 700', '"beta": 300, "alpha": 1024'),
     "node 3 sub 1: beta/alpha out of range 0..1023 (beta 300, alpha 1024)")
case("bad_target_range.json",
     sub(good, '"speed": -10, "q": 1, "next": [{"to": 2, "q": 410}, {"to": 3,',
         '"speed": -10, "q": 1, "next": [{"to": 2, "q": 410}, {"to": 9,'),
     "node 4 sub 1 next conn 1: target 9 beyond the last node (n_nodes 5)")
case("bad_target_start.json", sub(good, '"far": [{"to": 4, "q": 0}, {"to": 4,',
                                  '"far": [{"to": 0, "q": 0}, {"to": 4,'),
     "node 3 sub 0 far conn 0: connection to the start node")
case("bad_target_type.json", sub(good, '{"to": 3, "q": 410}', '{"to": null, "q": 410}'),
     'node 2 sub 0 next conn 0: "to" must be an integer, not null')
case("bad_extra_field.json", sub(good, '{"id": 1, "kind": "processing", "sub": [',
                              '{"id": 1, "kind": "processing", "sub": {"x": 1}, "old": ['),
     'node 1: unknown field "old"')
s, e = node_line(1)
case("bad_sub_type.json", good[:s] + '{"id": 1, "kind": "processing", "sub": "none"},\n    ' + good[e:],
     'node 1: "sub" must be an array, not a string')
s, e = node_line(4)
n4 = good[s:e]
case("bad_sub_count.json",
     good[:s] + n4.replace("\n    ]}", ",\n      " + n4.split("\n")[1].strip().rstrip(",") + "\n    ]}") + good[e:],
     'node 4: "sub" has 3 sub nodes, this build has GNP_SUBNODES = 2')
case("bad_conn_count.json",
     sub(good, '"speed": 10, "q": -4096, "next": [{"to": 3, "q": 410}, {"to": 1, "q": -205}]',
         '"speed": 10, "q": -4096, "next": [{"to": 3, "q": 410}]'),
     'node 2 sub 1: "next" has 1 connections, this build has GNP_CONNECTIONS = 2')
case("bad_missing_near.json", sub(good, '"q": 300, "near": [{"to": 1, "q": 1024}, {"to": 1, "q": 0}], ',
                                  '"q": 300, '),
     'node 3 sub 0: missing field "near"')
case("bad_checksum.json", re.sub(r'"checksum": "0x[0-9a-f]*"', '"checksum": "0x12345678"', good),
     "checksum: 0x")
case("bad_edited.json", sub(good, '"speed": 5,', '"speed": 6,'),
     'delete the "checksum" field')
case("bad_checksum_upper_x.json", sub(good, '"checksum": "0x', '"checksum": "0X'),
     'checksum: must be a string "0x" and 8 lowercase hex digits')
case("bad_checksum_short.json", re.sub(r'"checksum": "0x[0-9a-f]*"', '"checksum": "0x1f5ed6b"', good),
     'checksum: must be a string "0x" and 8 lowercase hex digits')
case("bad_checksum_upper_digits.json", re.sub(r'"checksum": "0x[0-9a-f]*"', '"checksum": "0x1F5ED6B4"', good),
     'checksum: must be a string "0x" and 8 lowercase hex digits')
# cJSON decodes \u0000 into a NUL that ends the C string: "small\u0000-5"
# would load as "small".
case("bad_name_escaped_nul.json", sub(good, '"small-5"', '"small\\u0000-5"'),
     "\\u0000 in a string: a NUL character is not allowed")
# Not UTF-8: a lone continuation byte, an overlong '/', an encoded surrogate
# (U+D800), a code point above U+10FFFF, a sequence cut short.
case("bad_utf8_continuation.json", good.encode().replace(b'"A"', b'"\x80A"', 1),
     "byte 0x80 is not valid UTF-8")
case("bad_utf8_overlong.json", good.encode().replace(b'"A"', b'"\xc0\xafA"', 1), "byte 0xc0 is not valid UTF-8")
case("bad_utf8_surrogate.json", good.encode().replace(b'"A"', b'"\xed\xa0\x80A"', 1),
     "byte 0xed is not valid UTF-8")
case("bad_utf8_above_max.json", good.encode().replace(b'"A"', b'"\xf4\x90\x80\x80A"', 1),
     "byte 0xf4 is not valid UTF-8")
case("bad_utf8_cut.json", good.encode().replace(b'"A"', b'"\xe2\x82A"', 1), "byte 0xe2 is not valid UTF-8")
case("bad_q_scale.json", sub(good, '"q_scale": 4096', '"q_scale": 1'), '"q_scale" is 1')

with open("expected.tsv", "w") as f:
    f.write("# file<TAB>text the load error must contain (made by make_bad.py)\n")
    for name, expect in cases:
        f.write("%s\t%s\n" % (name, expect))
