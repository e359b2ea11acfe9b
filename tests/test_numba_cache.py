"""The numba cache folder is keyed on every source file of the package, subpackages included: a jitted kernel
that inlines a function from another module (rotor_env.envs.kernel inlines rotor_env.physics.kernel.rk4_stages)
would otherwise keep stale machine code after that module changes (numba keys a cached kernel on its own file)."""

from rotor_env import _numba_cache


def test_hash_changes_with_a_file_in_a_subpackage(tmp_path):
    (tmp_path / "physics").mkdir()
    (tmp_path / "__init__.py").write_text("")
    kernel = tmp_path / "physics" / "kernel.py"
    kernel.write_text("X = 1\n")
    h1 = _numba_cache.source_hash(tmp_path)
    kernel.write_text("X = 2\n")
    assert _numba_cache.source_hash(tmp_path) != h1
    kernel.rename(tmp_path / "physics" / "kernel2.py")      # a moved file changes the key too
    assert _numba_cache.source_hash(tmp_path) not in (h1,)


def test_default_root_is_the_package():
    from pathlib import Path

    import rotor_env
    assert _numba_cache.source_hash() == _numba_cache.source_hash(Path(rotor_env.__file__).parent)
