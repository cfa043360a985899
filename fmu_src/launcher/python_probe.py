"""Describe this Python for the FMU's launcher: its shared library, its home
(the standard library) and its site-packages.

The build writes what it prints for the Python that builds the FMUs into each
FMU's ``resources/python.txt``; the launcher runs ``PYTHON python_probe.py``
(carried in ``resources/``) for the Python that ``$ROTORBEARING_PYTHON``
names.  One ``key=value`` per line, ``site`` repeated, UTF-8: the launcher, in
C, parses it without a library.  Standard library only.
"""
import os
import site
import sys
import sysconfig

HEADER = ("# The Python this FMU was built with: its launcher starts it in a host that has none.\n"
          "# Set ROTORBEARING_PYTHON to the path of a Python executable to use another one.\n")


def platform_folder() -> str:
    """The FMI binaries folder this Python's libraries belong in."""
    bits = "64" if sys.maxsize > 2 ** 32 else "32"
    if sys.platform == "win32":
        return "win" + bits
    if sys.platform == "darwin":
        return "darwin" + bits
    return "linux" + bits


def _loaded_libpython():
    """The libpython this very process runs on, if it runs on a shared one."""
    if sys.platform == "win32":
        import ctypes
        buffer = ctypes.create_unicode_buffer(32768)
        if ctypes.windll.kernel32.GetModuleFileNameW(ctypes.c_void_p(sys.dllhandle), buffer, len(buffer)):
            return buffer.value
        return None
    try:
        with open("/proc/self/maps", encoding="utf-8", errors="surrogateescape") as maps:
            for line in maps:
                fields = line.split(maxsplit=5)
                if len(fields) == 6 and os.path.basename(fields[5].strip()).startswith("libpython"):
                    return fields[5].strip()
    except OSError:
        pass
    return None


def shared_library():
    """The file of this Python's shared library, or None (a static build without one)."""
    loaded = _loaded_libpython()
    if loaded and os.path.isfile(loaded):
        return loaded
    # a statically linked executable may still have the shared library beside it (Debian's does)
    libdir = sysconfig.get_config_var("LIBDIR") or ""
    folders = [libdir, os.path.join(libdir, sysconfig.get_config_var("MULTIARCH") or "")]
    for folder in folders:
        for name in (sysconfig.get_config_var("INSTSONAME"), sysconfig.get_config_var("LDLIBRARY")):
            if name and (".so" in name or name.endswith(".dylib")):
                path = os.path.join(folder, name)
                if os.path.isfile(path):
                    return path
    return None


def site_folders() -> list:
    """The site-packages folders of this environment (a virtual environment's,
    the user's, the base's as this environment sees them), in sys.path order."""
    folders = list(site.getsitepackages()) if hasattr(site, "getsitepackages") else []
    if site.ENABLE_USER_SITE:
        folders.append(site.getusersitepackages())
    order = {os.path.normcase(os.path.abspath(p)): i for i, p in enumerate(sys.path)}
    folders = [f for f in dict.fromkeys(folders) if os.path.isdir(f)]
    return sorted(folders, key=lambda f: order.get(os.path.normcase(os.path.abspath(f)), len(order)))


def describe() -> dict:
    return {"platform": platform_folder(), "version": "%d.%d.%d" % sys.version_info[:3],
            "executable": sys.executable, "libpython": shared_library() or "", "home": sys.base_prefix,
            "site": site_folders()}


def format_description(description: dict, header: str = "") -> str:
    lines = []
    for key, value in description.items():
        for item in (value if isinstance(value, list) else [value]):
            if "\n" in item or "\r" in item:
                raise ValueError(f"{key} {item!r} has a line break: the launcher cannot read it")
            lines.append(f"{key}={item}")
    return header + "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.buffer.write(format_description(describe()).encode("utf-8", "surrogateescape"))
