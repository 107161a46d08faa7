"""Shared fixtures of the fmpy tests: the packed FMUs (built by `cargo run --release -p fmu-pack`)."""
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"


@pytest.fixture(scope="session")
def arm_fmu() -> str:
    path = FMU_DIR / "RigidFlexibleArm.fmu"
    assert path.exists(), f"{path} is missing: run `cargo run --release -p fmu-pack` first"
    return str(path)


@pytest.fixture(scope="session")
def controller_fmu() -> str:
    path = FMU_DIR / "IFNTSMC.fmu"
    assert path.exists(), f"{path} is missing: run `cargo run --release -p fmu-pack` first"
    return str(path)


@pytest.fixture(scope="session")
def cosim_binary() -> str:
    path = ROOT / "target" / "release" / "flexarm-cosim"
    assert path.exists(), f"{path} is missing: run `cargo build --release -p flexarm-cosim` first"
    return str(path)


@pytest.fixture(scope="session")
def ssp_dir() -> pathlib.Path:
    path = ROOT / "target" / "ssp"
    assert (path / "ifntsmc2.ssp").exists(), f"{path} has no systems: run `cargo run --release -p fmu-pack` first"
    return path


@pytest.fixture(scope="session")
def proxy_fmu() -> str:
    path = FMU_DIR / "RigProxy.fmu"
    assert path.exists(), f"{path} is missing: run `cargo run --release -p fmu-pack` first"
    return str(path)


@pytest.fixture(scope="session")
def emulator_binary() -> str:
    path = ROOT / "target" / "release" / "rig-emulator"
    assert path.exists(), f"{path} is missing: run `cargo build --release -p rig-emulator` first"
    return str(path)
