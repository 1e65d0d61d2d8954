/*
 * Minimal FMI 2.0 / FMI 3.0 Co-Simulation host, used to compare the linux64 and win64
 * binaries of the FMU (the Windows build runs under wine), through either standard's
 * functions (the library exports both). One source for both platforms:
 *   gcc -std=c99 -O2 -o fmu_host fmu_host.c -ldl -lm
 *   x86_64-w64-mingw32-gcc -std=c99 -O2 -static -o fmu_host.exe fmu_host.c
 *
 * usage: fmu_host LIB GUID VR_S VR_V VR_F AMPLITUDE FREQ STEP DURATION
 * Drives s(t) = a sin(2 pi f t) into VR_S and v(t) = ds/dt into VR_V, steps with a fixed
 * communication step, and prints the maximum of VR_F over the last period (%.17g).
 * Exit 0 on success, 1 on any error. FMU_HOST_LOGGING=1 turns the FMU's logging on;
 * FMU_HOST_FMI=3 drives the fmi3* functions (GUID is then the instantiation token).
 */
#ifdef _WIN32
/* MinGW's own printf: msvcrt's does not print %.17g exactly. */
#define __USE_MINGW_ANSI_STDIO 1
#include <windows.h>
#else
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#endif
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The FMI 2.0 types this host needs (fmi2TypesPlatform.h / fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef const char *fmi2String;
#define fmi2True 1
#define fmi2False 0
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef const char *fmi2GetVersionTYPE(void);
typedef const char *fmi2GetTypesPlatformTYPE(void);
typedef fmi2Component fmi2InstantiateTYPE(fmi2String, fmi2Type, fmi2String, fmi2String,
                                          const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status fmi2SetupExperimentTYPE(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real,
                                           fmi2Boolean, fmi2Real);
typedef fmi2Status fmi2ComponentOnlyTYPE(fmi2Component); /* Enter/ExitInitializationMode, Terminate */
typedef fmi2Status fmi2SetRealTYPE(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
typedef fmi2Status fmi2GetRealTYPE(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
typedef fmi2Status fmi2DoStepTYPE(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef void fmi2FreeInstanceTYPE(fmi2Component);

/* The FMI 3.0 types and functions this host needs (fmi3PlatformTypes.h /
 * fmi3FunctionTypes.h). fmi3Status has fmi2Status's values without fmi2Pending. */
#include <stdbool.h>
typedef void *fmi3Instance;
typedef void (*fmi3LogMessageCallback)(void *, int, const char *, const char *);
typedef fmi3Instance fmi3InstantiateCoSimulationTYPE(const char *, const char *, const char *, bool, bool,
                                                     bool, bool, const unsigned int[], size_t, void *,
                                                     fmi3LogMessageCallback, void (*)(void));
typedef int fmi3EnterInitializationModeTYPE(fmi3Instance, bool, double, double, bool, double);
typedef int fmi3InstanceOnlyTYPE(fmi3Instance); /* ExitInitializationMode, Terminate */
typedef int fmi3SetFloat64TYPE(fmi3Instance, const unsigned int[], size_t, const double[], size_t);
typedef int fmi3GetFloat64TYPE(fmi3Instance, const unsigned int[], size_t, double[], size_t);
typedef int fmi3DoStepTYPE(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);

/* void (*)(void) converts to and from any function pointer type without warnings. */
typedef void (*fn_t)(void);
#ifdef _WIN32
typedef HMODULE lib_t;
static lib_t lib_open(const char *path) { return LoadLibraryA(path); }
static fn_t lib_sym(lib_t lib, const char *name) { return (fn_t)GetProcAddress(lib, name); }
static void lib_close(lib_t lib) { FreeLibrary(lib); }
static const char *lib_error(void)
{
    static char msg[64];
    snprintf(msg, sizeof msg, "Windows error %lu", (unsigned long)GetLastError());
    return msg;
}
#else
typedef void *lib_t;
static lib_t lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static fn_t lib_sym(lib_t lib, const char *name)
{
    void *p = dlsym(lib, name);
    fn_t f;
    memcpy(&f, &p, sizeof f); /* ISO C has no void* -> function pointer cast */
    return f;
}
static void lib_close(lib_t lib) { dlclose(lib); }
static const char *lib_error(void) { return dlerror(); }
#endif

static const char *status_name(fmi2Status s)
{
    static const char *names[] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"};
    return (unsigned)s < sizeof names / sizeof names[0] ? names[s] : "(invalid status)";
}

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    va_list ap;
    (void)env;
    fprintf(stderr, "[fmu %s] %s %s: ", instance ? instance : "?", status_name(status), category ? category : "");
    if (message) { /* the standard makes message a printf format */
        va_start(ap, message);
        vfprintf(stderr, message, ap);
        va_end(ap);
    }
    fputc('\n', stderr);
}

static void log_message(void *env, int status, const char *category, const char *message)
{
    (void)env;
    fprintf(stderr, "[fmu] %s %s: %s\n", status_name((fmi2Status)status), category ? category : "",
            message ? message : "");
}

/* Worst status seen; decides whether fmi2FreeInstance may still be called. */
static fmi2Status worst = fmi2OK;

static int ok(fmi2Status s, const char *call)
{
    if (s == fmi2OK)
        return 1;
    if ((unsigned)s > (unsigned)worst)
        worst = s;
    fprintf(stderr, "fmu_host: %s returned %s\n", call, status_name(s));
    return s == fmi2Warning;
}

static int parse_real(const char *s, const char *what, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(*out)) {
        fprintf(stderr, "fmu_host: bad %s '%s'\n", what, s);
        return 0;
    }
    return 1;
}

static int parse_vr(const char *s, const char *what, fmi2ValueReference *out)
{
    char *end;
    unsigned long v;
    errno = 0;
    v = strtoul(s, &end, 10);
    if (errno || end == s || *end || *s == '-' || v > 0xFFFFFFFFul) {
        fprintf(stderr, "fmu_host: bad %s '%s'\n", what, s);
        return 0;
    }
    *out = (fmi2ValueReference)v;
    return 1;
}

#define RESOLVE(var, type, name)                                                         \
    do {                                                                                 \
        fn_t f_ = lib_sym(lib, name);                                                    \
        if (!f_) {                                                                       \
            fprintf(stderr, "fmu_host: %s does not export %s\n", argv[1], name);         \
            goto done;                                                                   \
        }                                                                                \
        var = (type *)f_;                                                                \
    } while (0)

/* The run of main() through the fmi3* functions: the same stroke, the same steps. Returns
 * 1 with the peak in *peak, 0 on an error (said on stderr). */
static int fmi3_run(lib_t lib, char **argv, unsigned int vr_s, unsigned int vr_v, unsigned int vr_f,
                    double a, double freq, double h, long n, long per_period, double *peak)
{
    const double pi = 3.14159265358979323846;
    const unsigned int vr_in[2] = {vr_s, vr_v};
    fmi2GetVersionTYPE *getVersion;
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3EnterInitializationModeTYPE *enterInit;
    fmi3InstanceOnlyTYPE *exitInit, *terminate;
    fmi3SetFloat64TYPE *setFloat64;
    fmi3GetFloat64TYPE *getFloat64;
    fmi3DoStepTYPE *doStep;
    fmi2FreeInstanceTYPE *freeInstance = NULL;
    fmi3Instance c = NULL;
    long k;
    int result = 0;

    RESOLVE(getVersion, fmi2GetVersionTYPE, "fmi3GetVersion");
    RESOLVE(instantiate, fmi3InstantiateCoSimulationTYPE, "fmi3InstantiateCoSimulation");
    RESOLVE(enterInit, fmi3EnterInitializationModeTYPE, "fmi3EnterInitializationMode");
    RESOLVE(exitInit, fmi3InstanceOnlyTYPE, "fmi3ExitInitializationMode");
    RESOLVE(setFloat64, fmi3SetFloat64TYPE, "fmi3SetFloat64");
    RESOLVE(getFloat64, fmi3GetFloat64TYPE, "fmi3GetFloat64");
    RESOLVE(doStep, fmi3DoStepTYPE, "fmi3DoStep");
    RESOLVE(terminate, fmi3InstanceOnlyTYPE, "fmi3Terminate");
    RESOLVE(freeInstance, fmi2FreeInstanceTYPE, "fmi3FreeInstance");
    if (!getVersion() || strcmp(getVersion(), "3.0") != 0) {
        fprintf(stderr, "fmu_host: not an FMI 3.0 binary (version %s)\n", getVersion() ? getVersion() : "NULL");
        goto done;
    }
    c = instantiate("fmu_host", argv[2], NULL, false, getenv("FMU_HOST_LOGGING") != NULL, false, false, NULL, 0,
                    NULL, log_message, NULL);
    if (!c) {
        fprintf(stderr, "fmu_host: fmi3InstantiateCoSimulation returned NULL (wrong token?)\n");
        goto done;
    }
    if (!ok((fmi2Status)enterInit(c, false, 0.0, 0.0, true, n * h), "fmi3EnterInitializationMode"))
        goto done;
    for (k = 0; k < n; k++) {
        double t = k * h, w = 2.0 * pi * freq, y, in[2], last;
        bool event, stop, early;
        in[0] = a * sin(w * t);
        in[1] = a * w * cos(w * t);
        if (!ok((fmi2Status)setFloat64(c, vr_in, 2, in, 2), "fmi3SetFloat64"))
            goto done;
        if (k == 0 && !ok((fmi2Status)exitInit(c), "fmi3ExitInitializationMode"))
            goto done;
        if (!ok((fmi2Status)doStep(c, t, h, true, &event, &stop, &early, &last), "fmi3DoStep") ||
            !ok((fmi2Status)getFloat64(c, &vr_f, 1, &y, 1), "fmi3GetFloat64"))
            goto done;
        if (!isfinite(y) || last != t + h || event || stop || early) {
            fprintf(stderr, "fmu_host: output %g, lastSuccessfulTime %.17g, flags %d%d%d at t = %.17g\n", y, last,
                    event, stop, early, t + h);
            goto done;
        }
        if (k >= n - per_period && y > *peak)
            *peak = y;
    }
    result = ok((fmi2Status)terminate(c), "fmi3Terminate");

done:
    if (c && worst != fmi2Fatal)
        freeInstance(c);
    return result;
}

int main(int argc, char **argv)
{
    const double pi = 3.14159265358979323846;
    fmi2ValueReference vr_s, vr_v, vr_f, vr_in[2];
    double a, freq, h, duration, peak = -HUGE_VAL;
    long n, k, per_period;
    int rc = 1;
    lib_t lib;
    fmi2Component c = NULL;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2GetVersionTYPE *getVersion;
    fmi2GetTypesPlatformTYPE *getTypesPlatform;
    fmi2InstantiateTYPE *instantiate;
    fmi2SetupExperimentTYPE *setupExperiment;
    fmi2ComponentOnlyTYPE *enterInit, *exitInit, *terminate;
    fmi2SetRealTYPE *setReal;
    fmi2GetRealTYPE *getReal;
    fmi2DoStepTYPE *doStep;
    fmi2FreeInstanceTYPE *freeInstance = NULL;
    const char *standard = getenv("FMU_HOST_FMI");
    int fmi3 = standard && strcmp(standard, "3") == 0;

    if (argc != 10) {
        fprintf(stderr, "usage: %s LIB GUID VR_S VR_V VR_F AMPLITUDE FREQ STEP DURATION\n", argv[0]);
        return 1;
    }
    if (!parse_vr(argv[3], "VR_S", &vr_s) || !parse_vr(argv[4], "VR_V", &vr_v) || !parse_vr(argv[5], "VR_F", &vr_f) ||
        !parse_real(argv[6], "AMPLITUDE", &a) || !parse_real(argv[7], "FREQ", &freq) ||
        !parse_real(argv[8], "STEP", &h) || !parse_real(argv[9], "DURATION", &duration))
        return 1;
    if (freq <= 0 || h <= 0 || duration < h) {
        fprintf(stderr, "fmu_host: need FREQ > 0, STEP > 0, DURATION >= STEP\n");
        return 1;
    }
    /* Integer step counts: t = k*h, no accumulated rounding, same sample times on both platforms. */
    n = lround(duration / h);
    per_period = lround(1.0 / (freq * h));
    if (per_period < 1)
        per_period = 1;
    if (per_period > n)
        fprintf(stderr, "fmu_host: warning: DURATION is shorter than one period\n");

    lib = lib_open(argv[1]);
    if (!lib) {
        fprintf(stderr, "fmu_host: cannot load %s: %s\n", argv[1], lib_error());
        return 1;
    }
    if (fmi3) {
        if (fmi3_run(lib, argv, vr_s, vr_v, vr_f, a, freq, h, n, per_period, &peak))
            rc = 0;
        goto printed;
    }
    RESOLVE(getVersion, fmi2GetVersionTYPE, "fmi2GetVersion");
    RESOLVE(getTypesPlatform, fmi2GetTypesPlatformTYPE, "fmi2GetTypesPlatform");
    RESOLVE(instantiate, fmi2InstantiateTYPE, "fmi2Instantiate");
    RESOLVE(setupExperiment, fmi2SetupExperimentTYPE, "fmi2SetupExperiment");
    RESOLVE(enterInit, fmi2ComponentOnlyTYPE, "fmi2EnterInitializationMode");
    RESOLVE(exitInit, fmi2ComponentOnlyTYPE, "fmi2ExitInitializationMode");
    RESOLVE(setReal, fmi2SetRealTYPE, "fmi2SetReal");
    RESOLVE(getReal, fmi2GetRealTYPE, "fmi2GetReal");
    RESOLVE(doStep, fmi2DoStepTYPE, "fmi2DoStep");
    RESOLVE(terminate, fmi2ComponentOnlyTYPE, "fmi2Terminate");
    RESOLVE(freeInstance, fmi2FreeInstanceTYPE, "fmi2FreeInstance");

    if (!getVersion() || strcmp(getVersion(), "2.0") != 0 || !getTypesPlatform() ||
        strcmp(getTypesPlatform(), "default") != 0) {
        fprintf(stderr, "fmu_host: not an FMI 2.0 'default' platform binary (version %s, types %s)\n",
                getVersion() ? getVersion() : "NULL", getTypesPlatform() ? getTypesPlatform() : "NULL");
        goto done;
    }
    c = instantiate("fmu_host", fmi2CoSimulation, argv[2], NULL, &cb, fmi2False,
                    getenv("FMU_HOST_LOGGING") ? fmi2True : fmi2False);
    if (!c) {
        fprintf(stderr, "fmu_host: fmi2Instantiate returned NULL (wrong GUID?)\n");
        goto done;
    }
    vr_in[0] = vr_s;
    vr_in[1] = vr_v;
    if (!ok(setupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, n * h), "fmi2SetupExperiment") ||
        !ok(enterInit(c), "fmi2EnterInitializationMode"))
        goto done;
    for (k = 0; k < n; k++) {
        double t = k * h, w = 2.0 * pi * freq, y;
        fmi2Real in[2];
        in[0] = a * sin(w * t);
        in[1] = a * w * cos(w * t);
        if (!ok(setReal(c, vr_in, 2, in), "fmi2SetReal"))
            goto done;
        if (k == 0 && !ok(exitInit(c), "fmi2ExitInitializationMode"))
            goto done;
        if (!ok(doStep(c, t, h, fmi2True), "fmi2DoStep") || !ok(getReal(c, &vr_f, 1, &y), "fmi2GetReal"))
            goto done;
        if (!isfinite(y)) {
            fprintf(stderr, "fmu_host: output is %g at t = %.17g\n", y, t + h);
            goto done;
        }
        if (k >= n - per_period && y > peak)
            peak = y;
    }
    if (!ok(terminate(c), "fmi2Terminate"))
        goto done;
    rc = 0;
printed:
    if (rc == 0) {
        printf("%.17g\n", peak);
        rc = fflush(stdout) == 0 ? 0 : 1;
    }

done:
    /* After fmi2Fatal the standard allows no further call into the FMU. */
    if (c && worst != fmi2Fatal)
        freeInstance(c);
    if (worst != fmi2Fatal)
        lib_close(lib);
    return rc;
}
