"""Tests of scripts/instruction_mix.py's reading of callgrind profiles and its grouping of
instructions, on a profile written by hand in callgrind's compressed format.

    python3 -m unittest discover -s scripts -p 'test_*.py'
"""

import unittest

from instruction_mix import group_of, self_costs

# Two objects and three functions, names given once and then by id; addresses absolute, relative
# (decimal and hexadecimal) and repeated; a call whose inclusive cost must not count.
PROFILE = """\
version: 1
positions: instr line
events: Ir
ob=(1) /lib/libm.so.6
fl=(1) s_sin.c
fn=(1) __sin
0x100 10 5
+4 11 5
* 12 2
ob=(2) /bin/solve
fl=(2) main.rs
fn=(2) main
0x2000 1 7
cob=(1)
cfi=(1)
cfn=(1)
calls=5 0x100
+0x10 2 99
+3 3 7
fn=(3) helper
-0x13 4 1
fn=(1)
ob=(1)
0x104 11 1
"""


class SelfCosts(unittest.TestCase):
    def test_costs_are_each_address_own_and_calls_are_left_out(self):
        costs = self_costs(PROFILE.splitlines())
        self.assertEqual(
            dict(costs),
            {
                ("/lib/libm.so.6", "__sin", 0x100): 5,
                ("/lib/libm.so.6", "__sin", 0x104): 5 + 2 + 1,
                ("/bin/solve", "main", 0x2000): 7,
                ("/bin/solve", "main", 0x2013): 7,
                ("/bin/solve", "helper", 0x2000): 1,
            },
        )

    def test_a_profile_without_instruction_positions_is_refused(self):
        with self.assertRaisesRegex(ValueError, "--dump-instr=yes"):
            self_costs(["positions: line", "events: Ir"])


class Groups(unittest.TestCase):
    def test_arithmetic_packed_and_scalar(self):
        self.assertEqual(group_of("mulpd", "%xmm1,%xmm0"), "f64 arithmetic, packed")
        self.assertEqual(group_of("vaddpd", "%ymm2,%ymm1,%ymm0"), "f64 arithmetic, packed")
        self.assertEqual(group_of("sqrtsd", "%xmm1,%xmm0"), "f64 arithmetic, scalar")
        self.assertEqual(group_of("vfmadd231pd", "%ymm2,%ymm1,%ymm0"), "fused multiply-add")

    def test_moves_by_where_their_operands_are(self):
        self.assertEqual(group_of("movapd", "0x10(%rsp),%xmm0"), "f64 loads")
        self.assertEqual(group_of("movups", "%xmm0,0x20(%rdi)"), "f64 stores")
        self.assertEqual(group_of("movapd", "%xmm1,%xmm0"), "f64 register copies")
        self.assertEqual(group_of("vmovdqu", "(%rsi),%ymm3"), "f64 loads")
        self.assertEqual(group_of("unpcklpd", "%xmm1,%xmm0"), "f64 other moves and shuffles")

    def test_the_rest(self):
        self.assertEqual(group_of("xorpd", "%xmm0,%xmm0"), "f64 logic, compares, conversions")
        self.assertEqual(group_of("ucomisd", "%xmm1,%xmm0"), "f64 logic, compares, conversions")
        self.assertEqual(group_of("jne", "1234"), "branches and calls")
        self.assertEqual(group_of("mov", "%rax,%rbx"), "integer moves")
        self.assertEqual(group_of("imul", "%rax,%rbx"), "integer arithmetic, compares and the rest")


if __name__ == "__main__":
    unittest.main()
