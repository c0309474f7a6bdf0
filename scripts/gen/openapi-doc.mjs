// Reading a generated OpenAPI document (api/openapi.json): its $refs
// looked up and followed, for the generators and checkers beside it.
export const resolver = (doc) => {
  const byRef = (ref) => ref.replace(/^#\//, "").split("/").reduce((o, k) => o[k], doc);
  // A schema with its $ref followed; the referring schema's own members
  // (e.g. "required") are merged over the target's.
  const resolve = (s) => {
    if (!s.$ref) return s;
    const { $ref, ...own } = s;
    const target = resolve(byRef($ref));
    return { ...target, ...own, required: [...(target.required ?? []), ...(own.required ?? [])] };
  };
  return { byRef, resolve };
};
