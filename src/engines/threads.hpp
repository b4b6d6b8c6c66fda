// The engines' only use of threads: start n pthreads, join every one of them.
#pragma once

#include <pthread.h>

#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>  // std::try_to_lock_t
#include <string>

namespace raycaster::detail {

using ThreadCreateFn = int (*)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);

// Test seam: the function used in place of pthread_create from now on; nullptr
// restores pthread_create. Not thread-safe: set it before rendering.
void set_thread_create_for_testing(ThreadCreateFn create);

// Runs work(i) for every i in [0, count), each on its own pthread, and joins
// them all before returning. If a worker throws, the first exception (in order
// of i) is rethrown after every thread has been joined; with `share`, its message
// is prefixed with share(i) and ": " (say "light engine, thread 1 of 2 (lights
// 4-7)"; share is called after the joins), see rethrow_naming. If starting thread
// k fails, threads 0..k-1 are joined and std::system_error is thrown, naming k.
void run_on_threads(std::size_t count, const std::function<void(std::size_t)>& work,
                    const std::function<std::string(std::size_t)>& share = {});

// Rethrows `error` with its message prefixed by `prefix` and ": ", keeping its
// kind: std::bad_alloc stays a bad_alloc, std::system_error keeps its code, the
// standard logic and runtime errors keep their type; any other std::exception
// becomes a std::runtime_error, and anything else is rethrown unchanged.
[[noreturn]] void rethrow_naming(const std::exception_ptr& error, const std::string& prefix);

// A pthread mutex held for the lifetime of the guard.
class PthreadMutex {
public:
    PthreadMutex() { pthread_mutex_init(&mutex_, nullptr); }
    ~PthreadMutex() { pthread_mutex_destroy(&mutex_); }
    PthreadMutex(const PthreadMutex&) = delete;
    PthreadMutex& operator=(const PthreadMutex&) = delete;

    class Lock {
    public:
        explicit Lock(PthreadMutex& m) : mutex_(m.mutex_) { pthread_mutex_lock(&mutex_); }
        // Takes the mutex only if no one holds it; owns() says whether it did.
        Lock(PthreadMutex& m, std::try_to_lock_t) : mutex_(m.mutex_), owns_(pthread_mutex_trylock(&mutex_) == 0) {}
        ~Lock() {
            if (owns_) pthread_mutex_unlock(&mutex_);
        }
        Lock(const Lock&) = delete;
        Lock& operator=(const Lock&) = delete;
        bool owns() const { return owns_; }

    private:
        pthread_mutex_t& mutex_;
        bool owns_ = true;
    };

private:
    pthread_mutex_t mutex_;
};

}  // namespace raycaster::detail
