/* The table of handlers (handlers.h). */
#include "handlers/handlers.h"

const srv_handler *const srv_handlers[] = {
    &srv_compute_handler, &srv_batch_handler, &srv_health_handler,
    &srv_metrics_handler, &srv_assets_handler, &srv_problems_handler,
};
const size_t srv_handler_count = sizeof srv_handlers / sizeof *srv_handlers;
