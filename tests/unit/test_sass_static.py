"""The static SASS reader: loop sizes from a listing, code bytes from a cubin, and the
PTX-version fallback of the assembler step (ptxas tests skip where there is none)."""
import shutil

import pytest

from studies import sass_static

LISTING = """
        .text.helper:
        /*0000*/                   DFMA R0, R0, R0, R0 ;
.L_x_0:
        /*0010*/                   BRA `(.L_x_0) ;
        .text.k_forces:
        /*0000*/                   MOV R1, c[0x0][0x28] ;
.L_x_1:
        /*0010*/                   IADD3 R2, R2, 0x1, RZ ;
.L_x_2:
        /*0020*/                   MUFU.RCP64H R5, R7 ;
        /*0030*/                   ISETP.NE.AND P0, PT, R2, R3, PT ;
        /*0040*/               @P0 BRA `(.L_x_2) ;
        /*0050*/                   DMUL R4, R4, R6 ;
        /*0060*/               @P1 BRA `(.L_x_1) ;
        /*0070*/                   BRA `(.L_x_3) ;
.L_x_3:
        /*0080*/                   EXIT ;
.L_x_4:
        /*0090*/                   BRA `(.L_x_4) ;
"""


def test_loops_are_the_backward_branches():
    # the inner loop is instructions 2-4, the outer 1-6, one reciprocal in both; the forward
    # branch to .L_x_3, the closing self-branch and the other function's code are none
    assert sass_static.loops(LISTING, "k_forces") == [(2, 4, 3, 1), (1, 6, 6, 1)]


def _chain(name, adds, version="8.0"):
    body = "\n".join("  add.f64 %fd2, %fd2, %fd1;" for _ in range(adds))
    return f""".version {version}
.target sm_90
.address_size 64
.visible .entry {name}(.param .u64 out, .param .f64 x)
{{
  .reg .f64 %fd<3>;
  .reg .b64 %rd<3>;
  ld.param.u64 %rd1, [out];
  ld.param.f64 %fd1, [x];
  cvta.to.global.u64 %rd2, %rd1;
  mov.f64 %fd2, %fd1;
{body}
  st.global.f64 [%rd2], %fd2;
  ret;
}}
"""


@pytest.mark.skipif(shutil.which("ptxas") is None, reason="no ptxas on this machine")
def test_code_bytes_grow_with_the_kernel(tmp_path):
    # FP64 additions are not reassociated: a chain of 50 is at least 49 instructions more
    short, _ = sass_static._assemble(_chain("short_chain", 1), str(tmp_path), "short_chain")
    long, _ = sass_static._assemble(_chain("long_chain", 50), str(tmp_path), "long_chain")
    assert short["instructions"] > 0 and long["instructions"] - short["instructions"] >= 49
    assert long["registers"] > 0 and long["spill_stores"] == 0


@pytest.mark.skipif(shutil.which("ptxas") is None, reason="no ptxas on this machine")
def test_a_ptx_version_newer_than_ptxas_is_lowered(tmp_path):
    info, _ = sass_static._assemble(_chain("newer", 3, version="99.9"), str(tmp_path), "newer")
    assert info["instructions"] >= 3


def test_help_prints_usage(capsys):
    with pytest.raises(SystemExit) as exit_:
        sass_static.main(["--help"])
    assert exit_.value.code == 0
    assert "usage: python -m studies.sass_static [-h] [scene] [key=value ...]" in capsys.readouterr().out
