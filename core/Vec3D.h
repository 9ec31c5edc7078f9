// SPDX-License-Identifier: MIT
#pragma once
/// \file Vec3D.h
/// A 3-vector with MercuryDPM's name and member names (X, Y, Z). Plain aggregate of three doubles, so arrays of it
/// are contiguous and the force loop inlines every operation.
#include <cmath>

namespace dpm {

struct Vec3D {
    double X = 0, Y = 0, Z = 0;

    constexpr Vec3D() = default;
    constexpr Vec3D(double x, double y, double z) : X(x), Y(y), Z(z) {}

    constexpr Vec3D operator+(const Vec3D& o) const { return {X + o.X, Y + o.Y, Z + o.Z}; }
    constexpr Vec3D operator-(const Vec3D& o) const { return {X - o.X, Y - o.Y, Z - o.Z}; }
    constexpr Vec3D operator-() const { return {-X, -Y, -Z}; }
    constexpr Vec3D operator*(double s) const { return {X * s, Y * s, Z * s}; }
    constexpr Vec3D operator/(double s) const { return {X / s, Y / s, Z / s}; }
    constexpr Vec3D& operator+=(const Vec3D& o) { X += o.X; Y += o.Y; Z += o.Z; return *this; }
    constexpr Vec3D& operator-=(const Vec3D& o) { X -= o.X; Y -= o.Y; Z -= o.Z; return *this; }
    constexpr Vec3D& operator*=(double s) { X *= s; Y *= s; Z *= s; return *this; }
    constexpr bool operator==(const Vec3D& o) const = default;

    static constexpr double dot(const Vec3D& a, const Vec3D& b) { return a.X * b.X + a.Y * b.Y + a.Z * b.Z; }
    static constexpr Vec3D cross(const Vec3D& a, const Vec3D& b) {
        return {a.Y * b.Z - a.Z * b.Y, a.Z * b.X - a.X * b.Z, a.X * b.Y - a.Y * b.X};
    }
    constexpr double getLengthSquared() const { return dot(*this, *this); }
    double getLength() const { return std::sqrt(getLengthSquared()); }
    Vec3D getUnitVector() const { const double l = getLength(); return l > 0 ? *this / l : Vec3D{}; }
    bool isFinite() const { return std::isfinite(X) && std::isfinite(Y) && std::isfinite(Z); }
    constexpr double operator[](int i) const { return i == 0 ? X : (i == 1 ? Y : Z); }
    constexpr double& operator[](int i) { return i == 0 ? X : (i == 1 ? Y : Z); }
};

constexpr Vec3D operator*(double s, const Vec3D& v) { return v * s; }

} // namespace dpm
