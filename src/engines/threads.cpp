#include "engines/threads.hpp"

#include <cerrno>
#include <exception>
#include <string>
#include <system_error>
#include <vector>

namespace raycaster::detail {
namespace {

ThreadCreateFn g_create = nullptr;

struct Task {
    const std::function<void(std::size_t)>* work = nullptr;
    std::size_t index = 0;
    std::exception_ptr error;
};

void* trampoline(void* arg) {
    auto* task = static_cast<Task*>(arg);
    try {
        (*task->work)(task->index);
    } catch (...) {
        task->error = std::current_exception();
    }
    return nullptr;
}

}  // namespace

void set_thread_create_for_testing(ThreadCreateFn create) { g_create = create; }

void run_on_threads(std::size_t count, const std::function<void(std::size_t)>& work) {
    const ThreadCreateFn create = g_create ? g_create : &pthread_create;
    std::vector<Task> tasks(count);
    std::vector<pthread_t> threads;
    threads.reserve(count);
    int failure = 0;
    for (std::size_t i = 0; i < count; ++i) {
        tasks[i].work = &work;
        tasks[i].index = i;
        pthread_t thread;
        failure = create(&thread, nullptr, &trampoline, &tasks[i]);
        if (failure != 0) break;
        threads.push_back(thread);
    }
    // Join whatever was started, whether or not every start succeeded.
    for (pthread_t thread : threads) pthread_join(thread, nullptr);

    if (failure != 0) {
        throw std::system_error(failure, std::generic_category(),
                                "could not start thread " + std::to_string(threads.size() + 1) + " of " +
                                    std::to_string(count) + " (the " + std::to_string(threads.size()) +
                                    " started were joined)");
    }
    for (const Task& task : tasks) {
        if (task.error) std::rethrow_exception(task.error);
    }
}

}  // namespace raycaster::detail
