/* The ranges of request members (see fields.h): the core's, the one
 * statement of each, and the few only the api reads. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fields.h"

/* Members the core never sees as such: max_displacement is converted to ya,
 * which the core checks in its own range; points makes the frequencies. */
static const ftmd_range api_ranges[] = {
    {"max_displacement", 0, INFINITY, 1, 1, "m"},
    {"max_velocity", 0, INFINITY, 1, 1, "m/s"},
    {"max_acceleration", 0, INFINITY, 1, 1, "m/s^2"},
    {"max_stroke", 0, INFINITY, 1, 1, ""},
    {"points", 2, FAPI_MAX_POINTS, 0, 0, ""},
    {"force_spread", 1, 1000, 0, 0, ""},
    {"detuning", 0, 0.5, 0, 0, ""},
    {"levels", 3, 101, 0, 0, ""},
    /* the load's amplitudes; the core bounds the fe they make */
    {"fe1", 0, INFINITY, 1, 1, ""},
    {"acceleration", 0, INFINITY, 1, 1, ""},
    {"displacement", 0, INFINITY, 1, 1, ""},
    {"unbalance", 0, INFINITY, 1, 1, "kg m"},
};

const ftmd_range *fapi_range_of(const char *name)
{
    const ftmd_range *r = ftmd_range_of(name);
    for (size_t i = 0; !r && i < sizeof api_ranges / sizeof *api_ranges; i++)
        if (!strcmp(name, api_ranges[i].name))
            r = &api_ranges[i];
    return r;
}

void fapi_range_text(const ftmd_range *r, int integral, char *dst, size_t cap)
{
    if (!r)
        snprintf(dst, cap, "a number");
    else if (integral)
        snprintf(dst, cap, "an integer in [%g, %g]", r->lo, r->hi);
    else
        snprintf(dst, cap, "a finite number in %c%g, %g%c%s%s",
                 r->lo_open ? '(' : '[', r->lo, r->hi, r->hi_open ? ')' : ']',
                 *r->unit ? " " : "", r->unit);
}
