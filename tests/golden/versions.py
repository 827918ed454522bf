"""The versions of the packages whose releases can change a golden byte besides datagen (a mesh's normals, a
float's last digit, an EXR's compression). make setup installs the ones in constraints.txt; goldens stored with
other versions are skipped, not failed, with the versions named."""
import importlib.metadata

PACKAGES = ("mitsuba", "drjit", "numpy", "scipy", "trimesh", "pymeshlab", "coacd", "pybullet", "OpenEXR",
            "pillow", "pyoidn", "opencv-python-headless")


def package_versions() -> dict[str, str]:
    return {name: importlib.metadata.version(name) for name in PACKAGES}


def version_mismatch(stored: dict) -> dict[str, tuple]:
    """Packages whose installed version differs from `stored` (a golden file's "versions"): name -> (stored, now)."""
    now = package_versions()
    return {name: (v, now.get(name)) for name, v in stored.get("versions", {}).items() if now.get(name) != v}
