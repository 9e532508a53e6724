/* diffpdf: see diffpdf.h. */
#include "diffpdf.h"

int dpdf_build(doc **out, const dif_result *r, time_t created, tv_err *err)
{
    (void)r;
    (void)created;
    *out = NULL;
    return tv_err_set(err, TV_EINTERNAL, "not yet");
}

int dpdf_write(const dif_result *r, const char *pdf_path, time_t created, tv_err *err)
{
    doc *d = NULL;
    int rc = dpdf_build(&d, r, created, err);
    if (!rc) rc = doc_write(d, pdf_path, err);
    doc_free(d);
    return rc;
}
