#!/usr/bin/env bash
# Writes tests/hostile/fields.txt: for every numeric and string member of
# every endpoint (docs/api.md), the request with that member given the wrong
# type, null, left out (when required) and out of its documented range, each
# with the problem docs/api.md promises.  run.sh checks that fields.txt is
# what this script writes, so edit the table below, then run
#   tests/hostile/gen-fields.sh > tests/hostile/fields.txt
# Needs jq.
set -euo pipefail -f # -f: no globbing of [0.5] and {}
HERE=$(cd "$(dirname "$0")" && pwd)

# Valid requests, one per endpoint and form; each mutation changes one
# member.  Physical systems use m1 = k1 = 1 (ω1 = 1 rad/s, x_s = N/k1 = 1 m),
# so 1 nondimensional frequency is 1/(2π) = 0.159 Hz.
declare -A base=(
    [response]='{"system":{"r":0.1,"omega_a":0.95,"xi1":0.01,"xi2":0.01,"mu":0.3,"fe":1},"omega":[0.9,1.0]}'
    [response-si]='{"physical":{"m1":1,"k1":1,"c1":0.02,"m2":0.1,"k2":0.09,"c2":0.002,"mu":0.3,"normal_force":1,"force":1},"frequency_hz":[0.15,0.16]}'
    [limit-friction]='{"system":{"r":0.1,"omega_a":1,"xi1":0.01,"xi2":0.01,"mu":0.3,"fe":1},"omega":{"from":0.5,"to":1.5,"points":11}}'
    [design]='{"r":0.1,"fe":1,"xi1":0.01}'
    [design-minmax]='{"r":0.1,"fe":1,"xi1":0.01,"criterion":"minmax","xi2":0.01}'
    [design-si]='{"physical":{"m1":1,"k1":1,"c1":0.02,"m2":0.1,"normal_force":1,"force":1}}'
    [inverse-design]='{"fe":1,"ya":5,"xi1":0.01}'
    [inverse-design-minmax]='{"fe":1,"ya":5,"xi1":0.01,"criterion":"minmax","xi2":0.01}'
    [inverse-design-si]='{"physical":{"m1":1,"k1":1,"c1":0.02,"normal_force":1,"force":1,"max_displacement":5}}'
    [simulate]='{"system":{"r":0.1,"omega_a":0.95,"xi1":0.01,"xi2":0.01,"mu":0.3,"fe":1},"omega":0.9,"periods":10,"record_periods":1,"samples_per_period":8}'
    [simulate-si]='{"physical":{"m1":1,"k1":1,"c1":0.02,"m2":0.1,"k2":0.09,"c2":0.002,"mu":0.3,"normal_force":1,"force":1},"frequency_hz":0.15,"periods":10}'
)

# BASE POINTER KIND [BAD...]
#   KIND: req (a required number: also left out), def (a number with a
#   default), elem (a number not left out here: a list element, or
#   frequency_hz, whose absence names /omega, see cases.txt), int (an
#   integer with a default), str (a string choice), none (not allowed in
#   this form: any value is refused).
#   Each BAD value is refused with invalid-field at POINTER, unless written
#   V=TYPE (that problem type at POINTER) or V>PTR (invalid-field at PTR:
#   an SI member out of range is blamed on the one that sets the derived
#   parameter, docs/api.md "physical").
# Besides the BAD values written here, every member with a range gets the
# values just outside it, read from api/openapi.json, which is generated
# from the core's range table (core/params.c): a bound refused as such
# (exclusive), half a positive minimum or the minimum less one, twice the
# maximum (not for a member whose excess is another problem, V=TYPE).  A
# range changed in that table moves these cases with it.
spec='
response /system/r req 0 -1 1e-10 1.5e6 1e308 -1e308
response /system/omega_a req 0 -0.5 1.5e6 1e308
response /system/xi1 def -0.01 1 1.5 1e308
response /system/xi2 def -0.01 1 1e308
response /system/mu req -0.1 1.5e6 1e308
response /system/fe req 0 -1 2e6 1e308
response /omega/0 elem 0 1e-4 1001 -1 1e308
response /method str
response-si /physical/m1 req 0 -1 1e12>/physical/m2
response-si /physical/k1 req 0 -1
response-si /physical/c1 def -0.01 2>/physical/c1
response-si /physical/m2 req 0 -1 2e6>/physical/m2
response-si /physical/k2 req 0 -1 1e13>/physical/k2
response-si /physical/c2 def -0.001 1>/physical/c2
response-si /physical/mu req -0.1 1.5e6
response-si /physical/normal_force req 0 -1 1e-7>/physical/force
response-si /physical/force req 0 -1 1e7>/physical/force
response-si /frequency_hz/1 elem 0 1e-5 200 -1
limit-friction /system/r req 0 1.5e6
limit-friction /system/mu def -0.1 1.5e6
limit-friction /omega/from req 0 1e-4 1001
limit-friction /omega/to req 1e-4 1001 0.4>/omega/to
limit-friction /omega/points req 1 0 2.5 -3 100001=too-large 1e308=too-large
design /r req 0 -1 1e-10 1.5e6 1e308
design /fe req 0 -1 2e6 1e308
design /xi1 def -0.01 1 1e308
design /criterion str
design /xi2 none
design-minmax /xi2 def -0.01 1 1e308
design-si /physical/m1 req 0 -1
design-si /physical/k1 req 0 -1
design-si /physical/c1 def -0.01
design-si /physical/m2 req 0 -1 1e7>/physical/m2
design-si /physical/normal_force req 0 -1
design-si /physical/force req 0 -1 1e7>/physical/force
inverse-design /fe req 0 -1 2e6 1e308
inverse-design /ya req 0 -1 2e6 1e308
inverse-design /xi1 def -0.01 1 1e308
inverse-design /criterion str
inverse-design-minmax /xi2 def -0.01 1
inverse-design-si /physical/m1 req 0 -1
inverse-design-si /physical/k1 req 0 -1
inverse-design-si /physical/c1 def -0.01
inverse-design-si /physical/normal_force req 0 -1
inverse-design-si /physical/force req 0 -1
inverse-design-si /physical/max_displacement req 0 -1
simulate /system/r req 0 1.5e6
simulate /system/mu req -0.1
simulate /system/fe req 0
simulate /omega req 0 1e-4 1001 -1 1e308
simulate /periods int 0 -1 1.5 100001 1e308
simulate /record_periods int 0 1.5 100001 1e308
simulate /samples_per_period int 0 3 1.5 10001 1e308
simulate-si /frequency_hz elem 0 1e-5 200 -1
simulate-si /physical/force req 0 -1
'

# The bad values every member gets: not of its type, and null.
wrong_number='"0.5" true [0.5] {} null'
wrong_string='1 true ["minmax"] {} null "" "nope"'

# One JSON line per mutation, then one jq applies them all.
mutation() { # NAME VARIANT POINTER TYPE FIELD VALUE|-
    local del=false v=$6
    [ "$v" = - ] && del=true v=null
    printf '{"name":"%s","variant":"%s","ptr":"%s","type":"%s","field":"%s","del":%s,"v":%s}\n' \
        "$1" "$2" "$3" "$4" "$5" "$del" "$v"
}

# The values just outside the range of member NAME in api/openapi.json
# (nothing for a member without one).
outside() { # NAME
    jq -r --arg n "$1" '
        [.. | objects | .properties? // empty | .[$n]? // empty
         | select(.type == "number" or .type == "integer")] | first // {}
        | [ (if .exclusiveMinimum != null then .exclusiveMinimum
             elif .minimum != null then
                 (if .minimum > 0 then .minimum / 2 else .minimum - 1 end)
             else empty end),
            (if .exclusiveMaximum != null then .exclusiveMaximum
             elif .maximum != null then .maximum * 2 else empty end) ]
        | map(tostring) | join(" ")' "$HERE/../../api/openapi.json"
}

mutations() {
    local variant ptr kind bad slug values v type field i name extra
    while read -r variant ptr kind bad; do
        [ -n "$variant" ] || continue
        slug=${ptr#/} slug=${slug//\//.}
        name=${ptr##*/}
        case $name in [0-9]*) name=${ptr%/*} name=${name##*/} ;; esac
        extra=""
        # A member whose excess has a problem type of its own keeps its cases.
        case " $bad" in *=*) name="" ;; esac
        for v in $(outside "$name"); do
            case " $bad " in *" $v "* | *" $v>"* | *" $v="*) ;; *) extra="$extra $v" ;; esac
        done
        case $kind in
        str | none) values=$wrong_string ;;
        *) values="$wrong_number $bad$extra" ;;
        esac
        if [ "$kind" = req ]; then
            mutation "$variant:$slug:missing" "$variant" "$ptr" invalid-field "$ptr" -
        fi
        i=0
        for v in $values; do
            type=invalid-field field=$ptr
            case $v in
            *=*) type=${v#*=} v=${v%%=*} ;;
            *'>'*) field=${v#*>} v=${v%%>*} ;;
            esac
            i=$((i + 1))
            mutation "$variant:$slug:$i" "$variant" "$ptr" "$type" "$field" "$v"
        done
    done <<<"$spec"
}

bases=$(for k in "${!base[@]}"; do printf '"%s":%s\n' "$k" "${base[$k]}"; done |
    paste -sd, -)
echo "# Generated by tests/hostile/gen-fields.sh: do not edit, edit the generator."
echo "# NAME ENDPOINT STATUS TYPE FIELD BODY (see run.sh)"
mutations | jq -r --argjson base "{$bases}" '
    (.ptr | ltrimstr("/") | split("/") | map(tonumber? // .)) as $p
    | (.variant | sub("-si$"; "") | sub("-minmax$"; "")) as $endpoint
    | $base[.variant] as $b | .v as $v
    | (if .del then $b | delpaths([$p]) else $b | setpath($p; $v) end) as $body
    | "\(.name) \($endpoint) 422 \(.type) \(.field) \($body | tojson)"'
