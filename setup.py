"""Build step of lammps-drops: compiles the sph/tabeos LAMMPS plugin.

The plugin is a plain shared library loaded by LAMMPS (``plugin load``), not a
Python extension, but setuptools' build_ext compiles it well: it is built
against the headers shipped in the pinned LAMMPS wheel and MPICH's mpi.h from
the mpich wheel, both found through importlib (the wheel's CMake config is
broken, see docs/building.md).  It is named ``dropsplugin.so`` because LAMMPS
auto-loads only files ending in ``plugin.so`` from LAMMPS_PLUGIN_PATH.
"""
import importlib.metadata as md
import importlib.util
import os
import shutil
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


def _lammps_include() -> str:
    spec = importlib.util.find_spec("lammps")
    if spec is None or spec.origin is None:
        raise RuntimeError("the lammps wheel is not installed in the build environment")
    inc = Path(spec.origin).parent / "include" / "lammps"
    if not (inc / "pair.h").is_file():
        raise RuntimeError(f"LAMMPS headers not found in {inc}")
    return str(inc)


def _mpi_include() -> str:
    for f in md.files("mpich") or []:
        if str(f).endswith("include/mpi.h"):
            return str(Path(f.locate()).parent)
    raise RuntimeError("mpi.h from the mpich wheel not found")


def _lammps_version_string() -> str:
    # 2025.7.22.4.0 -> "22 Jul 2025", the string LAMMPS compares at plugin load
    months = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()
    y, m, d = md.version("lammps").split(".")[:3]
    return f"{int(d)} {months[int(m) - 1]} {y}"


class BuildPlugin(build_ext):
    def get_ext_filename(self, fullname):
        # lammps_drops.engine.lib.dropsplugin -> lammps_drops/engine/lib/dropsplugin.so
        return os.path.join(*fullname.split(".")) + ".so"

    def build_extension(self, ext):
        ext.include_dirs = [_lammps_include(), _mpi_include()]
        ext.define_macros = [
            ("LAMMPS_SMALLBIG", None),
            ("MPICH_SKIP_MPICXX", None),
            ("LAMMPS_DROPS_LAMMPS_VERSION", f'"{_lammps_version_string()}"'),
        ]
        super().build_extension(ext)


class BuildPyWithTemplates(build_py):
    """Ship the top-level templates/ inside the package as lammps_drops/templates."""

    def run(self):
        super().run()
        dst = Path(self.build_lib) / "lammps_drops" / "templates"
        if dst.exists():
            shutil.rmtree(dst)
        shutil.copytree(HERE / "templates", dst)


plugin = Extension(
    "lammps_drops.engine.lib.dropsplugin",
    # one file a concern (pair_sph_tabeos_*.cpp: EOS table, pair loop, density, surface; the fix)
    sources=sorted(str(p.relative_to(HERE)) for p in (HERE / "lammps_drops/engine/src").glob("*.cpp")),
    language="c++",
    extra_compile_args=["-std=c++17", "-O3", "-fPIC", "-fno-math-errno", "-fno-trapping-math"] + os.environ.get("LAMMPS_DROPS_CXXFLAGS", "").split(),
    # no liblammps on the link line: its symbols come from the host process
)

setup(ext_modules=[plugin], cmdclass={"build_ext": BuildPlugin, "build_py": BuildPyWithTemplates})
