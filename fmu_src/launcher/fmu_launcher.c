/* The binary of each pythonfmu FMU of this project: a launcher in front of
 * pythonfmu's export library, which it carries beside itself
 * (binaries/<platform>/pythonfmu-export.so or .dll).
 *
 * pythonfmu's library runs the Python model, but only in a process that has
 * libpython's symbols already, with a module path that finds numpy and numba,
 * and it breaks the exit of a process that still has it loaded (README, "What
 * a host needs").  A host loads this launcher instead.  It
 *
 * - at the first fmi2Instantiate: uses the process's Python if it has one
 *   (fmpy, libcosimpy); otherwise loads the Python recorded at build time in
 *   resources/python.txt, or the one $ROTORBEARING_PYTHON names, with its
 *   symbols global, starts it on a thread of its own (its home, its
 *   executable, its site-packages), checks that numpy and numba import, and
 *   only then loads the export library.  Any failure: fmi2Instantiate returns
 *   NULL and says what is missing, to the logger and to stderr;
 * - forwards every FMI call to the export library;
 * - at process exit: clears the export library's interpreter state while it
 *   is still alive (its own destructor would free it twice), then finalizes
 *   the interpreter it started, on the thread that started it.
 *
 * Once it has started Python it never unloads: numpy cannot be initialized
 * twice in one process, so an interpreter finalized at dlclose could never come
 * back for a later load.  (In a Python host it unloads as the host wishes; the
 * export library stays, as numba's symbols pin it anyway.)
 *
 * The Python C API is reached by name at run time (no Python.h): the launcher
 * works with any Python 3.10 or newer, whichever the host or
 * $ROTORBEARING_PYTHON brings.  Only functions whose signatures are stable
 * across those versions are used. */
#ifndef _WIN32
#define _GNU_SOURCE
#endif
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "fmi2Functions.h"

#ifdef _WIN32
#include <windows.h>
#include <tlhelp32.h>
#define PLATFORM "win64"
#define LIBRARY_SUFFIX ".dll"
#define SEP '\\'
typedef HMODULE library_t;
#else
#include <dlfcn.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#define PLATFORM "linux64"
#define LIBRARY_SUFFIX ".so"
#define SEP '/'
typedef void *library_t;
extern char **environ;
#endif

#define EXPORT_LIBRARY "pythonfmu-export" LIBRARY_SUFFIX
#define OVERRIDE_ENV "ROTORBEARING_PYTHON"
#define QUIET_ENV "ROTORBEARING_FMU_QUIET"
#define MAX_PATH_LEN 4096
#define MAX_SITES 16
#define MESSAGE_LEN 8192

/* -- the Python C API, by name ------------------------------------------------ */
typedef struct PyObjectOpaque PyObject;
static struct {
    int (*IsInitialized)(void);
    void (*SetProgramName)(const wchar_t *);
    void (*SetPythonHome)(const wchar_t *);
    void (*InitializeEx)(int);
    int (*FinalizeEx)(void);
    void *(*SaveThread)(void);
    void (*RestoreThread)(void *);
    int (*RunSimpleStringFlags)(const char *, void *);
    PyObject *(*SysGetObject)(const char *);
    const char *(*UnicodeAsUTF8)(PyObject *);
    int (*GILStateCheck)(void);
    wchar_t *(*DecodeLocale)(const char *, size_t *);
} py;

/* -- pythonfmu's export library ------------------------------------------------- */
static struct {
    fmi2SetDebugLoggingTYPE *SetDebugLogging;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2GetStringTYPE *GetString;
    fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2SetStringTYPE *SetString;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi2SetRealInputDerivativesTYPE *SetRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE *GetRealOutputDerivatives;
    fmi2DoStepTYPE *DoStep;
    fmi2CancelStepTYPE *CancelStep;
    fmi2GetStatusTYPE *GetStatus;
    fmi2GetRealStatusTYPE *GetRealStatus;
    fmi2GetIntegerStatusTYPE *GetIntegerStatus;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus;
    fmi2GetStringStatusTYPE *GetStringStatus;
    void (*finalize)(void); /* finalizePythonInterpreter: clears its static interpreter state */
} fmu;

/* -- what is known about the Python to start -------------------------------------- */
typedef struct {
    char source[2 * MAX_PATH_LEN]; /* where the description came from, for messages */
    char platform[32];
    char version[64];
    char executable[MAX_PATH_LEN];
    char libpython[MAX_PATH_LEN];
    char home[MAX_PATH_LEN];
    char sites[MAX_SITES][MAX_PATH_LEN];
    int n_sites;
} python_t;

enum { NOT_TRIED, READY, FAILED };
static int state = NOT_TRIED;
static char failure[MESSAGE_LEN];    /* why this FMU cannot run in this process; sticks */
static char model_name[256] = "FMU"; /* the model identifier, from this library's file name */
static char binaries[MAX_PATH_LEN];  /* the folder this library is in */
static int owns_python;              /* the launcher started the interpreter */
static int exited;

/* -- platform glue ------------------------------------------------------------------- */
#ifdef _WIN32
static CRITICAL_SECTION lock;
static INIT_ONCE lock_once = INIT_ONCE_STATIC_INIT;
static BOOL CALLBACK init_lock(PINIT_ONCE once, PVOID p, PVOID *c) {
    (void)once; (void)p; (void)c;
    InitializeCriticalSection(&lock);
    return TRUE;
}
static void lock_acquire(void) { InitOnceExecuteOnce(&lock_once, init_lock, NULL, NULL); EnterCriticalSection(&lock); }
static void lock_release(void) { LeaveCriticalSection(&lock); }

static wchar_t *widen(const char *utf8) { /* malloc'ed; never freed where Python keeps it */
    int n = MultiByteToWideChar(CP_UTF8, 0, utf8, -1, NULL, 0);
    wchar_t *w = n > 0 ? malloc(n * sizeof *w) : NULL;
    if (w) MultiByteToWideChar(CP_UTF8, 0, utf8, -1, w, n);
    return w;
}
static library_t library_open(const char *path, int global) {
    (void)global;
    wchar_t *w = widen(path);
    library_t lib = w ? LoadLibraryExW(w, NULL, LOAD_WITH_ALTERED_SEARCH_PATH) : NULL;
    free(w);
    return lib;
}
static void *library_symbol(library_t lib, const char *name) { return (void *)GetProcAddress(lib, name); }
static const char *library_error(void) {
    static char text[512];
    DWORD code = GetLastError();
    int n = (int)FormatMessageA(FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS, NULL, code, 0, text,
                                sizeof text, NULL);
    while (n > 0 && strchr("\r\n .", text[n - 1])) text[--n] = 0;
    if (n <= 0) snprintf(text, sizeof text, "error %lu", (unsigned long)code);
    return text;
}
static int file_exists(const char *path) {
    wchar_t *w = widen(path);
    DWORD attributes = w ? GetFileAttributesW(w) : INVALID_FILE_ATTRIBUTES;
    free(w);
    return attributes != INVALID_FILE_ATTRIBUTES && !(attributes & FILE_ATTRIBUTE_DIRECTORY);
}
static int same_file(const char *a, const char *b) { return _stricmp(a, b) == 0; }
#else
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static void lock_acquire(void) { pthread_mutex_lock(&lock); }
static void lock_release(void) { pthread_mutex_unlock(&lock); }

static library_t library_open(const char *path, int global) {
    return dlopen(path, RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
}
static void *library_symbol(library_t lib, const char *name) { return dlsym(lib, name); }
static const char *library_error(void) {
    const char *e = dlerror();
    return e ? e : "unknown error";
}
static int file_exists(const char *path) { return access(path, R_OK) == 0; }
static int same_file(const char *a, const char *b) {
    char ra[MAX_PATH_LEN], rb[MAX_PATH_LEN];
    return realpath(a, ra) && realpath(b, rb) && strcmp(ra, rb) == 0;
}
#endif

/* -- messages ------------------------------------------------------------------------- */
static void report(const fmi2CallbackFunctions *functions, fmi2String instance, const char *message) {
    const char *quiet = getenv(QUIET_ENV);
    if (!(quiet && strcmp(quiet, "1") == 0)) {
        fprintf(stderr, "%s\n", message);
        fflush(stderr);
    }
    if (functions && functions->logger)
        functions->logger(functions->componentEnvironment, instance ? instance : model_name, fmi2Error,
                          "logStatusError", "%s", message);
}

static void fail(const char *format, ...) {
    char detail[MESSAGE_LEN - 512];
    va_list args;
    va_start(args, format);
    vsnprintf(detail, sizeof detail, format, args);
    va_end(args);
    snprintf(failure, sizeof failure,
             "%s: cannot start the Python that runs this FMU: %s. Set " OVERRIDE_ENV
             " to the path of a Python executable (3.10 or newer, a shared build, with numpy and numba "
             "installed) to run it with that one.",
             model_name, detail);
    state = FAILED;
}

/* -- where this library is --------------------------------------------------------------- */
static void locate_self(void) {
    char path[MAX_PATH_LEN] = "";
#ifdef _WIN32
    HMODULE self = NULL;
    wchar_t wide[MAX_PATH_LEN];
    if (GetModuleHandleExW(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                           (LPCWSTR)(void *)&locate_self, &self) &&
        GetModuleFileNameW(self, wide, MAX_PATH_LEN))
        WideCharToMultiByte(CP_UTF8, 0, wide, -1, path, sizeof path, NULL, NULL);
#else
    Dl_info info;
    if (dladdr((void *)&locate_self, &info) && info.dli_fname) snprintf(path, sizeof path, "%s", info.dli_fname);
#endif
    char *slash = strrchr(path, SEP);
#ifdef _WIN32
    char *other = strrchr(path, '/');
    if (other > slash) slash = other;
#endif
    if (!slash) return;
    *slash = 0;
    snprintf(binaries, sizeof binaries, "%s", path);
    snprintf(model_name, sizeof model_name, "%s", slash + 1);
    char *dot = strrchr(model_name, '.');
    if (dot) *dot = 0;
}

/* Keep this library loaded for good once it holds Python (see the top). */
static void pin_self(void) {
#ifdef _WIN32
    HMODULE self;
    GetModuleHandleExW(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_PIN,
                       (LPCWSTR)(void *)&pin_self, &self);
#else
    Dl_info info;
    if (dladdr((void *)&pin_self, &info) && info.dli_fname)
        dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

/* The resources folder from the URI the host gives (file:///path, file:/path,
 * file://localhost/path, %XX escapes); "" if it is not a file URI. */
static void resources_from_uri(const char *uri, char *out, size_t size) {
    out[0] = 0;
    if (!uri || strncmp(uri, "file:", 5) != 0) return;
    const char *p = uri + 5;
    if (strncmp(p, "///", 3) == 0) p += 2;
    else if (strncmp(p, "//localhost/", 12) == 0) p += 11;
    else if (strncmp(p, "//", 2) == 0) return; /* a remote host */
#ifdef _WIN32
    if (p[0] == '/' && p[1] && p[2] == ':') p++; /* /C:/... */
#endif
    size_t n = 0;
    for (; *p && n + 1 < size; p++) {
        if (p[0] == '%' && p[1] && p[2]) {
            char hex[3] = {p[1], p[2], 0};
            out[n++] = (char)strtol(hex, NULL, 16);
            p += 2;
        } else {
            out[n++] = *p;
        }
    }
    out[n] = 0;
    while (n > 1 && (out[n - 1] == '/' || out[n - 1] == '\\')) out[--n] = 0;
}

/* -- describing a Python ---------------------------------------------------------------- */
static void parse_description(const char *text, python_t *python) {
    const char *line = text;
    while (*line) {
        const char *end = strpbrk(line, "\r\n");
        size_t length = end ? (size_t)(end - line) : strlen(line);
        const char *eq = memchr(line, '=', length);
        if (line[0] != '#' && eq) {
            size_t klen = (size_t)(eq - line), vlen = length - klen - 1;
            char *target = NULL;
            size_t tsize = 0;
#define FIELD(name) if (klen == strlen(#name) && strncmp(line, #name, klen) == 0) { target = python->name; tsize = sizeof python->name; }
            FIELD(platform) FIELD(version) FIELD(executable) FIELD(libpython) FIELD(home)
#undef FIELD
            if (klen == 4 && strncmp(line, "site", 4) == 0 && python->n_sites < MAX_SITES) {
                target = python->sites[python->n_sites++];
                tsize = MAX_PATH_LEN;
            }
            if (target && vlen < tsize) {
                memcpy(target, eq + 1, vlen);
                target[vlen] = 0;
            }
        }
        if (!end) break;
        line = end + 1;
    }
}

static int read_file(const char *path, char *text, size_t size) {
    FILE *file = fopen(path, "rb");
    if (!file) return 0;
    size_t n = fread(text, 1, size - 1, file);
    text[n] = 0;
    fclose(file);
    return 1;
}

/* The last line of a program's output that is not blank (in place). */
static const char *last_line(char *text) {
    size_t n = strlen(text);
    while (n > 0 && strchr("\r\n \t", text[n - 1])) text[--n] = 0;
    while (n > 0 && text[n - 1] != '\n') n--;
    return text[n] ? text + n : "no output";
}

/* Run `EXECUTABLE PROBE` and collect what it prints. */
static int run_probe(const char *executable, const char *probe, char *out, size_t size, char *error, size_t esize) {
    size_t n = 0;
#ifdef _WIN32
    SECURITY_ATTRIBUTES inherit = {sizeof inherit, NULL, TRUE};
    HANDLE reader, writer;
    if (!CreatePipe(&reader, &writer, &inherit, 0)) {
        snprintf(error, esize, "cannot make a pipe: %s", library_error());
        return 0;
    }
    SetHandleInformation(reader, HANDLE_FLAG_INHERIT, 0);
    char command[3 * MAX_PATH_LEN];
    snprintf(command, sizeof command, "\"%s\" \"%s\"", executable, probe);
    wchar_t *wcommand = widen(command);
    STARTUPINFOW startup = {0};
    PROCESS_INFORMATION process;
    startup.cb = sizeof startup;
    startup.dwFlags = STARTF_USESTDHANDLES;
    /* stdin NUL, stdout and stderr the pipe: Python refuses to start on a
     * standard handle that is not valid, and its error is wanted anyway */
    HANDLE null = CreateFileW(L"NUL", GENERIC_READ, FILE_SHARE_READ | FILE_SHARE_WRITE, &inherit, OPEN_EXISTING, 0,
                              NULL);
    startup.hStdOutput = writer;
    startup.hStdError = writer;
    startup.hStdInput = null;
    BOOL started = wcommand && CreateProcessW(NULL, wcommand, NULL, NULL, TRUE, CREATE_NO_WINDOW, NULL, NULL,
                                              &startup, &process);
    free(wcommand);
    CloseHandle(writer);
    if (null != INVALID_HANDLE_VALUE) CloseHandle(null);
    if (!started) {
        snprintf(error, esize, "cannot run it: %s", library_error());
        CloseHandle(reader);
        return 0;
    }
    DWORD got;
    while (n + 1 < size && ReadFile(reader, out + n, (DWORD)(size - 1 - n), &got, NULL) && got > 0) n += got;
    CloseHandle(reader);
    WaitForSingleObject(process.hProcess, INFINITE);
    DWORD code = 1;
    GetExitCodeProcess(process.hProcess, &code);
    CloseHandle(process.hProcess);
    CloseHandle(process.hThread);
    out[n] = 0;
    if (code != 0) {
        snprintf(error, esize, "running it failed (exit status %lu): %s", (unsigned long)code, last_line(out));
        return 0;
    }
#else
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) {
        snprintf(error, esize, "cannot make a pipe: %s", strerror(errno));
        return 0;
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 2); /* its error is wanted for the message */
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
    char *argv[] = {(char *)executable, (char *)probe, NULL};
    pid_t pid;
    int spawned = posix_spawn(&pid, executable, &actions, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    close(pipe_fds[1]);
    if (spawned != 0) {
        snprintf(error, esize, "cannot run it: %s", strerror(spawned));
        close(pipe_fds[0]);
        return 0;
    }
    ssize_t got;
    while (n + 1 < size && (got = read(pipe_fds[0], out + n, size - 1 - n)) != 0) {
        if (got < 0) {
            if (errno == EINTR) continue;
            break;
        }
        n += (size_t)got;
    }
    close(pipe_fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    out[n] = 0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        snprintf(error, esize, "running it failed (%s %d): %s", WIFEXITED(status) ? "exit status" : "signal",
                 WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status), last_line(out));
        return 0;
    }
#endif
    return 1;
}

/* The Python to start: $ROTORBEARING_PYTHON's, else the one recorded at build time. */
static int describe_python(const char *resources, python_t *python) {
    static char text[64 * 1024];
    char path[MAX_PATH_LEN + 64];
    memset(python, 0, sizeof *python);
    const char *chosen = getenv(OVERRIDE_ENV);
    if (chosen && *chosen) {
        char error[MAX_PATH_LEN + 256];
        snprintf(path, sizeof path, "%s%cpython_probe.py", resources, SEP);
        snprintf(python->source, sizeof python->source, "the Python that " OVERRIDE_ENV " names (%s)", chosen);
        if (!file_exists(path)) {
            fail("%s is missing from the FMU", path);
            return 0;
        }
        if (!run_probe(chosen, path, text, sizeof text, error, sizeof error)) {
            fail(OVERRIDE_ENV "=%s: %s", chosen, error);
            return 0;
        }
    } else {
        snprintf(path, sizeof path, "%s%cpython.txt", resources, SEP);
        snprintf(python->source, sizeof python->source, "the Python recorded at build time in %s", path);
        if (!read_file(path, text, sizeof text)) {
            fail("%s is missing from the FMU (it names the Python the FMU was built with)", path);
            return 0;
        }
    }
    parse_description(text, python);
    if (strcmp(python->platform, PLATFORM) != 0) {
        fail("%s is one for %s, not for " PLATFORM, python->source,
             python->platform[0] ? python->platform : "no platform");
        return 0;
    }
    if (!python->libpython[0]) {
        fail("%s has no shared libpython (a static build cannot be loaded by a host)", python->source);
        return 0;
    }
    return 1;
}

#ifdef _WIN32
/* pythonfmu's DLL imports python3.dll (the stable ABI's) and the Visual C++
 * runtime by name: Windows binds those names to modules already loaded, so
 * load the ones a Python installation carries beside its python3X.dll. */
static void preload_beside(const char *libpython) {
    static const char *names[] = {"python3.dll", "vcruntime140.dll", "vcruntime140_1.dll", "msvcp140.dll"};
    char path[MAX_PATH_LEN + 32];
    const char *slash = strrchr(libpython, '\\'), *other = strrchr(libpython, '/');
    if (other > slash) slash = other;
    if (!slash) return;
    for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
        snprintf(path, sizeof path, "%.*s\\%s", (int)(slash - libpython), libpython, names[i]);
        if (file_exists(path)) library_open(path, 1);
    }
}
#endif

/* -- starting Python ------------------------------------------------------------------------- */
static const char *missing_function; /* what bind_python did not find */
static int bind_python(library_t lib) {
#define BIND(field, name) if (!(*(void **)&py.field = library_symbol(lib, name))) { missing_function = name; return 0; }
    BIND(IsInitialized, "Py_IsInitialized") BIND(SetProgramName, "Py_SetProgramName")
    BIND(SetPythonHome, "Py_SetPythonHome") BIND(InitializeEx, "Py_InitializeEx") BIND(FinalizeEx, "Py_FinalizeEx")
    BIND(SaveThread, "PyEval_SaveThread") BIND(RestoreThread, "PyEval_RestoreThread")
    BIND(RunSimpleStringFlags, "PyRun_SimpleStringFlags") BIND(SysGetObject, "PySys_GetObject")
    BIND(UnicodeAsUTF8, "PyUnicode_AsUTF8") BIND(GILStateCheck, "PyGILState_Check")
    BIND(DecodeLocale, "Py_DecodeLocale")
#undef BIND
    return 1;
}

/* The library of the process's Python, if it has one: the module that
 * exports Py_IsInitialized to the whole process. */
static library_t process_python(char *path, size_t size) {
    path[0] = 0;
#ifdef _WIN32
    HANDLE snapshot = CreateToolhelp32Snapshot(TH32CS_SNAPMODULE, 0);
    if (snapshot == INVALID_HANDLE_VALUE) return NULL;
    MODULEENTRY32W entry;
    entry.dwSize = sizeof entry;
    library_t found = NULL;
    for (BOOL more = Module32FirstW(snapshot, &entry); more && !found; more = Module32NextW(snapshot, &entry)) {
        if (_wcsnicmp(entry.szModule, L"python3", 7) == 0 && GetProcAddress(entry.hModule, "Py_IsInitialized")) {
            found = entry.hModule;
            WideCharToMultiByte(CP_UTF8, 0, entry.szExePath, -1, path, (int)size, NULL, NULL);
        }
    }
    CloseHandle(snapshot);
    return found;
#else
    void *symbol = dlsym(RTLD_DEFAULT, "Py_IsInitialized");
    Dl_info info;
    if (!symbol || !dladdr(symbol, &info) || !info.dli_fname) return NULL;
    snprintf(path, size, "%s", info.dli_fname);
    /* the object that defines it, with a handle that sees its symbols */
    library_t lib = dlopen(info.dli_fname[0] ? info.dli_fname : NULL, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL);
    return lib ? lib : dlopen(NULL, RTLD_NOW);
#endif
}

/* Python code run in the started interpreter: the recorded site folders (a
 * virtual environment's among them) go on sys.path the way site.py adds them,
 * then numpy and numba must import. */
static const char SETUP_CODE[] =
    "import os, site, sys\n"
    "def _rotorbearing_setup(folders):\n"
    "    for folder in folders:\n"
    "        if os.path.isdir(folder) and folder not in sys.path:\n"
    "            site.addsitedir(folder)\n"
    "    problems = []\n"
    "    if sys.version_info < (3, 10):\n"
    "        problems.append('Python %d.%d is too old (3.10 or newer is needed)' % sys.version_info[:2])\n"
    "    for name in ('numpy', 'numba'):\n"
    "        try:\n"
    "            __import__(name)\n"
    "        except Exception as error:\n"
    "            problems.append('%s cannot be imported (%s: %s)' % (name, type(error).__name__, error))\n"
    "    return '; '.join(problems)\n";
/* then: sys._rotorbearing_launcher = _rotorbearing_setup([the folders]) */
static const char SETUP_END[] = "])\ndel _rotorbearing_setup, os, site, sys\n";

/* a Python bytes literal of any path: b'\x2f\x74...' */
static size_t append_bytes_literal(char *out, size_t at, size_t size, const char *text) {
    at += (size_t)snprintf(out + at, at < size ? size - at : 0, "os.fsdecode(b'");
    for (const unsigned char *c = (const unsigned char *)text; *c && at + 8 < size; c++)
        at += (size_t)snprintf(out + at, size - at, "\\x%02x", *c);
    at += (size_t)snprintf(out + at, at < size ? size - at : 0, "'),");
    return at;
}

/* A path as Python takes it before it runs: UTF-8 on Windows, the locale's
 * encoding with surrogate escapes elsewhere (Py_DecodeLocale, as python does
 * with its command line). */
static wchar_t *python_string(const char *path) {
#ifdef _WIN32
    return widen(path);
#else
    return py.DecodeLocale(path, NULL);
#endif
}

typedef struct {
    python_t *python; /* NULL: start with Python's own defaults */
    char result[MESSAGE_LEN / 2];
    int done, ok, stop;
#ifdef _WIN32
    HANDLE thread, ready, finish;
#else
    pthread_t thread;
    pthread_mutex_t mutex;
    pthread_cond_t cond;
#endif
} interpreter_t;
static interpreter_t interpreter;

static void signal_ready(int ok) {
    interpreter.ok = ok;
#ifdef _WIN32
    interpreter.done = 1;
    SetEvent(interpreter.ready);
#else
    pthread_mutex_lock(&interpreter.mutex);
    interpreter.done = 1;
    pthread_cond_broadcast(&interpreter.cond);
    pthread_mutex_unlock(&interpreter.mutex);
#endif
}

static void wait_for_stop(void) {
#ifdef _WIN32
    WaitForSingleObject(interpreter.finish, INFINITE);
#else
    pthread_mutex_lock(&interpreter.mutex);
    while (!interpreter.stop) pthread_cond_wait(&interpreter.cond, &interpreter.mutex);
    pthread_mutex_unlock(&interpreter.mutex);
#endif
}

/* The thread that owns the interpreter: Python's "main thread" for as long
 * as it lives; it initializes it, then waits to finalize it. */
#ifdef _WIN32
static DWORD WINAPI interpreter_thread(LPVOID unused)
#else
static void *interpreter_thread(void *unused)
#endif
{
    (void)unused;
    python_t *python = interpreter.python;
    static char code[sizeof SETUP_CODE + sizeof SETUP_END + MAX_SITES * (4 * MAX_PATH_LEN + 32) + 64];
    if (python) {
        /* both strings must outlive the interpreter: never freed */
        wchar_t *program = python->executable[0] ? python_string(python->executable) : NULL;
        wchar_t *home = python->home[0] ? python_string(python->home) : NULL;
        if (program) py.SetProgramName(program);
        if (home) py.SetPythonHome(home);
    }
    py.InitializeEx(0); /* 0: the host's signal handlers stay the host's */
    size_t at = (size_t)snprintf(code, sizeof code, "%ssys._rotorbearing_launcher = _rotorbearing_setup([", SETUP_CODE);
    for (int i = 0; python && i < python->n_sites; i++)
        at = append_bytes_literal(code, at, sizeof code, python->sites[i]);
    snprintf(code + at, sizeof code - at, "%s", SETUP_END);
    int ok = py.RunSimpleStringFlags(code, NULL) == 0;
    PyObject *result = ok ? py.SysGetObject("_rotorbearing_launcher") : NULL;
    const char *text = result ? py.UnicodeAsUTF8(result) : NULL;
    if (!ok || !text)
        snprintf(interpreter.result, sizeof interpreter.result, "setting up its module path failed (see stderr)");
    else
        snprintf(interpreter.result, sizeof interpreter.result, "%s", text);
    py.RunSimpleStringFlags("import sys\nsys.__dict__.pop('_rotorbearing_launcher', None)\ndel sys\n", NULL);
    void *thread_state = py.SaveThread();
    signal_ready(interpreter.result[0] == 0);
    wait_for_stop();
    py.RestoreThread(thread_state);
    py.FinalizeEx();
    return 0;
}

static int start_interpreter(python_t *python) {
    interpreter.python = python;
#ifdef _WIN32
    interpreter.ready = CreateEventW(NULL, TRUE, FALSE, NULL);
    interpreter.finish = CreateEventW(NULL, TRUE, FALSE, NULL);
    interpreter.thread = CreateThread(NULL, 0, interpreter_thread, NULL, 0, NULL);
    if (!interpreter.thread) return 0;
    WaitForSingleObject(interpreter.ready, INFINITE);
#else
    pthread_mutex_init(&interpreter.mutex, NULL);
    pthread_cond_init(&interpreter.cond, NULL);
    if (pthread_create(&interpreter.thread, NULL, interpreter_thread, NULL) != 0) return 0;
    pthread_mutex_lock(&interpreter.mutex);
    while (!interpreter.done) pthread_cond_wait(&interpreter.cond, &interpreter.mutex);
    pthread_mutex_unlock(&interpreter.mutex);
#endif
    owns_python = 1;
    return 1;
}

#ifndef _WIN32
static void stop_interpreter(void) {
    pthread_mutex_lock(&interpreter.mutex);
    interpreter.stop = 1;
    pthread_cond_broadcast(&interpreter.cond);
    pthread_mutex_unlock(&interpreter.mutex);
    pthread_join(interpreter.thread, NULL);
}
#endif

/* -- exit --------------------------------------------------------------------------------------- */
#ifndef _WIN32
/* Registered with atexit once the export library and numpy/numba are loaded,
 * so it runs before their static destructors (exit runs handlers last
 * registered first). */
static void at_exit(void) {
    lock_acquire();
    if (!exited) {
        exited = 1;
        if (fmu.finalize) fmu.finalize(); /* the export library's interpreter state, while it is alive */
        /* a host that exits from inside an FMI callback holds the GIL: the
         * interpreter cannot be finalized from here then, and is left as it is */
        if (owns_python && !py.GILStateCheck()) stop_interpreter();
    }
    lock_release();
}
#endif
/* On Windows a process's exit ends all its threads before DLLs are told:
 * the interpreter cannot be finalized then, and the system reclaims it; the
 * export library clears its own state at its DLL_PROCESS_DETACH. */

/* -- the first fmi2Instantiate ------------------------------------------------------------------------ */
static int load_export_library(void) {
    char path[MAX_PATH_LEN + 64];
    snprintf(path, sizeof path, "%s%c" EXPORT_LIBRARY, binaries, SEP);
    library_t lib = library_open(path, 0);
    if (!lib) {
        fail("cannot load pythonfmu's library %s: %s", path, library_error());
        return 0;
    }
#define BIND(name) if (!(*(void **)&fmu.name = library_symbol(lib, "fmi2" #name))) { fail("%s has no fmi2" #name, path); return 0; }
    BIND(SetDebugLogging) BIND(Instantiate) BIND(FreeInstance) BIND(SetupExperiment) BIND(EnterInitializationMode)
    BIND(ExitInitializationMode) BIND(Terminate) BIND(Reset) BIND(GetReal) BIND(GetInteger) BIND(GetBoolean)
    BIND(GetString) BIND(SetReal) BIND(SetInteger) BIND(SetBoolean) BIND(SetString) BIND(GetFMUstate)
    BIND(SetFMUstate) BIND(FreeFMUstate) BIND(SerializedFMUstateSize) BIND(SerializeFMUstate)
    BIND(DeSerializeFMUstate) BIND(GetDirectionalDerivative) BIND(SetRealInputDerivatives)
    BIND(GetRealOutputDerivatives) BIND(DoStep) BIND(CancelStep) BIND(GetStatus) BIND(GetRealStatus)
    BIND(GetIntegerStatus) BIND(GetBooleanStatus) BIND(GetStringStatus)
#undef BIND
    *(void **)&fmu.finalize = library_symbol(lib, "finalizePythonInterpreter");
    return 1;
}

static void prepare(fmi2String resource_location) {
    static python_t python;
    char resources[MAX_PATH_LEN + 32], present[MAX_PATH_LEN];
    resources_from_uri(resource_location, resources, sizeof resources);
    if (!resources[0]) { /* the FMU's layout: binaries/<platform>/ beside resources/ */
        snprintf(resources, sizeof resources, "%s%c..%c..%cresources", binaries, SEP, SEP, SEP);
    }

    int described = 0;
    library_t lib = process_python(present, sizeof present);
    if (!lib) {
        if (!describe_python(resources, &python)) return;
        described = 1;
        lib = library_open(python.libpython, 1); /* global: the export library and numpy bind to it */
        if (!lib) {
            fail("%s: its library %s cannot be loaded: %s", python.source, python.libpython, library_error());
            return;
        }
        snprintf(present, sizeof present, "%s", python.libpython);
#ifdef _WIN32
        preload_beside(python.libpython);
#endif
    }
    if (!bind_python(lib)) {
        fail("%s lacks %s, which the FMU calls to start it", present, missing_function);
        return;
    }
    if (!py.IsInitialized()) {
        /* nobody started it yet (a host without Python, or one that only loaded
         * libpython): start it, with the recorded home and site-packages if it is
         * the described Python, else with Python's own defaults */
        if (!described) {
            described = describe_python(resources, &python) && same_file(present, python.libpython);
            failure[0] = 0;
            state = NOT_TRIED;
        }
        if (!start_interpreter(described ? &python : NULL)) {
            fail("cannot start a thread for it");
            return;
        }
        pin_self();
#ifndef _WIN32
        if (!interpreter.ok) atexit(at_exit);
#endif
        if (!interpreter.ok) {
            /* it stays up (numpy cannot be started twice) and is finalized at exit */
            if (described)
                fail("%s (%s): %s", python.source, python.executable, interpreter.result);
            else
                fail("the Python the host loaded (%s): %s", present, interpreter.result);
            return;
        }
    } /* else a Python host (fmpy, libcosimpy): its interpreter, its environment */
    if (!load_export_library()) return;
#ifndef _WIN32
    atexit(at_exit); /* after the export library and numpy/numba are loaded: see at_exit */
#endif
    state = READY;
}

/* -- the FMI functions -------------------------------------------------------------------------------- */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    lock_acquire();
    if (state == NOT_TRIED) {
        locate_self();
        prepare(fmuResourceLocation);
    }
    int ready = state == READY && !exited;
    lock_release();
    if (!ready) {
        report(functions, instanceName, exited ? "the process is exiting: no new instance" : failure);
        return NULL;
    }
    return fmu.Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, visible, loggingOn);
}

/* A component exists only if fmi2Instantiate succeeded, so the export library
 * is loaded.  After the exit handler ran (a host that frees its instances from
 * its own exit handlers or static destructors, which run after it) Python is
 * gone: the calls then do nothing and fail, and the memory goes with the process. */
#define LIVE(c) ((c) && !exited)
void fmi2FreeInstance(fmi2Component c) { if (LIVE(c)) fmu.FreeInstance(c); }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[]) {
    return LIVE(c) ? fmu.SetDebugLogging(c, on, n, categories) : fmi2Error;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance, fmi2Real start,
                               fmi2Boolean stop_defined, fmi2Real stop) {
    return LIVE(c) ? fmu.SetupExperiment(c, tolerance_defined, tolerance, start, stop_defined, stop) : fmi2Error;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return LIVE(c) ? fmu.EnterInitializationMode(c) : fmi2Error; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return LIVE(c) ? fmu.ExitInitializationMode(c) : fmi2Error; }
fmi2Status fmi2Terminate(fmi2Component c) { return LIVE(c) ? fmu.Terminate(c) : fmi2Error; }
fmi2Status fmi2Reset(fmi2Component c) { return LIVE(c) ? fmu.Reset(c) : fmi2Error; }

#define GETSET(Kind, type)                                                                                 \
    fmi2Status fmi2Get##Kind(fmi2Component c, const fmi2ValueReference vr[], size_t n, type value[]) {      \
        return LIVE(c) ? fmu.Get##Kind(c, vr, n, value) : fmi2Error;                                             \
    }                                                                                                      \
    fmi2Status fmi2Set##Kind(fmi2Component c, const fmi2ValueReference vr[], size_t n, const type value[]) { \
        return LIVE(c) ? fmu.Set##Kind(c, vr, n, value) : fmi2Error;                                             \
    }
GETSET(Real, fmi2Real)
GETSET(Integer, fmi2Integer)
GETSET(Boolean, fmi2Boolean)
GETSET(String, fmi2String)
#undef GETSET

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { return LIVE(c) ? fmu.GetFMUstate(c, s) : fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { return LIVE(c) ? fmu.SetFMUstate(c, s) : fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { return LIVE(c) ? fmu.FreeFMUstate(c, s) : fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size) {
    return LIVE(c) ? fmu.SerializedFMUstateSize(c, s, size) : fmi2Error;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte bytes[], size_t size) {
    return LIVE(c) ? fmu.SerializeFMUstate(c, s, bytes, size) : fmi2Error;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate *s) {
    return LIVE(c) ? fmu.DeSerializeFMUstate(c, bytes, size, s) : fmi2Error;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference unknown[], size_t n_unknown,
                                        const fmi2ValueReference known[], size_t n_known, const fmi2Real dv_known[],
                                        fmi2Real dv_unknown[]) {
    return LIVE(c) ? fmu.GetDirectionalDerivative(c, unknown, n_unknown, known, n_known, dv_known, dv_unknown) : fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    return LIVE(c) ? fmu.SetRealInputDerivatives(c, vr, n, order, value) : fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    return LIVE(c) ? fmu.GetRealOutputDerivatives(c, vr, n, order, value) : fmi2Error;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    return LIVE(c) ? fmu.DoStep(c, t, h, no_prior) : fmi2Error;
}
fmi2Status fmi2CancelStep(fmi2Component c) { return LIVE(c) ? fmu.CancelStep(c) : fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    return LIVE(c) ? fmu.GetStatus(c, s, value) : fmi2Error;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    return LIVE(c) ? fmu.GetRealStatus(c, s, value) : fmi2Error;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    return LIVE(c) ? fmu.GetIntegerStatus(c, s, value) : fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    return LIVE(c) ? fmu.GetBooleanStatus(c, s, value) : fmi2Error;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    return LIVE(c) ? fmu.GetStringStatus(c, s, value) : fmi2Error;
}
