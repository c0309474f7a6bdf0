/* Core refusals as problems: the JSON Pointer of the request member a core
 * field name stands for. */
#include <stdio.h>
#include <string.h>

#include "request.h"

/* SI member that stands for a nondimensional parameter of the core. */
static const char *si_alias(const char *name)
{
    static const char *const alias[][2] = {
        {"r", "m2"},   {"omega_a", "k2"}, {"xi1", "c1"},
        {"xi2", "c2"}, {"fe", "force"},   {"ya", "max_displacement"},
        {"omega_band", "frequency_band"}};
    for (size_t i = 0; i < sizeof alias / sizeof alias[0]; i++)
        if (!strcmp(name, alias[i][0]))
            return alias[i][1];
    return name;
}

/* The pointer of the request member the core's field name stands for:
 * a top-level member of that name, else a member of system/physical, else
 * the system/physical object itself. */
static void core_pointer(const fapi_input *in, const char *name, char *dst,
                         size_t cap)
{
    const char *object = in->physical ? "physical" : "system";
    const json_t *child = json_object_get(in->echo, object);
    dst[0] = '\0';
    if (!*name)
        return;
    if (!strcmp(name, "omega") && in->freq_name) {
        fapi_pointer(dst, cap, "", in->freq_name);
    } else if (!strcmp(name, "fe") && in->load_member) {
        fapi_pointer(dst, cap, "/load", in->load_member);
    } else if (!strcmp(name, "ya") && in->physical) {
        static const char *const target[] = {
            "max_displacement", "max_velocity", "max_acceleration"};
        fapi_pointer(dst, cap, "/physical", target[in->quantity]);
    } else if (!strcmp(name, "omega_band") || !strcmp(name, "load") ||
               !strcmp(name, "quantity")) {
        /* members of the request even when absent: the one to give */
        fapi_pointer(dst, cap, "", in->physical ? si_alias(name) : name);
    } else if (json_object_get(in->echo, in->physical ? si_alias(name) : name)) {
        fapi_pointer(dst, cap, "", in->physical ? si_alias(name) : name);
    } else if (child) {
        const char *member = in->physical ? si_alias(name) : name;
        char base[32];
        fapi_pointer(base, sizeof base, "", object);
        if (json_object_get(child, member))
            fapi_pointer(dst, cap, base, member);
        else
            snprintf(dst, cap, "%s", base);
    }
}

int fapi_core_fault(const fapi_input *in, const ftmd_error *err, fapi_fault *f)
{
    char pointer[sizeof f->field];
    core_pointer(in, err->field, pointer, sizeof pointer);
    return fapi_fault_set(f, fapi_fault_type_of(err->code), pointer, "%s",
                          err->text);
}

fapi_fault *fapi_out_refusal(fapi_out *o)
{
    o->failed = 1;
    return &o->fault;
}

void fapi_input_frequency_pointer(const fapi_input *in, size_t i, char *dst,
                                  size_t cap)
{
    fapi_pointer(dst, cap, "", in->freq_name);
    if (in->freq_listed) {
        size_t n = strlen(dst);
        snprintf(dst + n, cap - n, "/%zu", i);
    }
}
