#include "engines/threads.hpp"

#include <cerrno>
#include <exception>
#include <new>
#include <stdexcept>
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

namespace {

// A bad_alloc that says where it happened.
class NamedBadAlloc final : public std::bad_alloc {
public:
    explicit NamedBadAlloc(std::string what) : what_(std::move(what)) {}
    const char* what() const noexcept override { return what_.c_str(); }

private:
    std::string what_;
};

}  // namespace

void rethrow_naming(const std::exception_ptr& error, const std::string& prefix) {
    try {
        std::rethrow_exception(error);
    } catch (const std::bad_alloc& e) {
        throw NamedBadAlloc(prefix + ": " + e.what());
    } catch (const std::system_error& e) {
        // what() already holds the code's message; keep the code, not a second copy.
        throw std::system_error(e.code(), prefix + ": " + e.what());
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(prefix + ": " + e.what());
    } catch (const std::out_of_range& e) {
        throw std::out_of_range(prefix + ": " + e.what());
    } catch (const std::length_error& e) {
        throw std::length_error(prefix + ": " + e.what());
    } catch (const std::domain_error& e) {
        throw std::domain_error(prefix + ": " + e.what());
    } catch (const std::logic_error& e) {
        throw std::logic_error(prefix + ": " + e.what());
    } catch (const std::range_error& e) {
        throw std::range_error(prefix + ": " + e.what());
    } catch (const std::overflow_error& e) {
        throw std::overflow_error(prefix + ": " + e.what());
    } catch (const std::underflow_error& e) {
        throw std::underflow_error(prefix + ": " + e.what());
    } catch (const std::exception& e) {
        throw std::runtime_error(prefix + ": " + e.what());
    }
    // Not reached: anything that is not a std::exception (no message to extend)
    // left the try block unchanged. Said again for [[noreturn]].
    std::rethrow_exception(error);
}

void run_on_threads(std::size_t count, const std::function<void(std::size_t)>& work,
                    const std::function<std::string(std::size_t)>& share) {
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
        if (!task.error) continue;
        if (share) rethrow_naming(task.error, share(task.index));
        std::rethrow_exception(task.error);
    }
}

}  // namespace raycaster::detail
